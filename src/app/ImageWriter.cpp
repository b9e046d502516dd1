#include "app/ImageWriter.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <unistd.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <osg/Image>
#include <osgDB/ReadFile>
#include <osgDB/Registry>

#include "app/ExitCodes.h"
#include "data/InputFile.h"
#include "data/PngCheck.h"
#include "data/TemporaryFiles.h"

namespace nebula {

namespace fs = std::filesystem;

namespace {

std::string temporaryPathFor(const std::string& path)
{
    const fs::path target(path);
    // Same folder (so rename is atomic), hidden, unique per process, same extension (some
    // encoders choose by extension).
    return (target.parent_path() /
            ("." + target.stem().string() + temporaryMarker() +
             target.extension().string()))
        .string();
}

}  // namespace

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write)
{
    const std::string tmp = temporaryPathFor(path);
    const TemporaryFileRegistration registration(tmp);  // removed by a SIGINT/SIGTERM handler
    try {
        write(tmp);
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        std::remove(tmp.c_str());
        throw InputError("cannot write " + path + ": " + reason);
    }
}

void ensureWritableDirectory(const std::string& directory)
{
    std::error_code ec;
    fs::create_directories(directory, ec);
    if (ec) throw InputError("cannot create output folder " + directory + ": " + ec.message());
    if (!fs::is_directory(directory)) throw InputError("output path " + directory + " is not a folder");
    if (::access(directory.c_str(), W_OK | X_OK) != 0)
        throw InputError("output folder " + directory + " is not writable: " + std::strerror(errno));
    // What an interrupted or killed earlier run left here (a later run is where that is seen).
    for (const std::string& stale : removeStaleTemporaries(directory))
        std::cerr << "[nebula] removed " << stale << ", left by a process that no longer runs\n";
}

void writePng(const std::string& path, const LdrImage& image)
{
    osgDB::ReaderWriter* png = osgDB::Registry::instance()->getReaderWriterForExtension("png");
    if (!png) throw std::runtime_error("OSG's png plugin (osgdb_png) is not installed");
    // OSG images start at the bottom row; ours at the top.
    osg::ref_ptr<osg::Image> osgImage = new osg::Image;
    osgImage->allocateImage(image.width, image.height, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    const size_t rowBytes = size_t(image.width) * 4;
    for (int row = 0; row < image.height; ++row)
        std::memcpy(osgImage->data(0, image.height - 1 - row), &image.rgba[row * rowBytes], rowBytes);

    writeAtomically(path, [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) throw InputError("cannot write " + path + ": " + std::strerror(errno));
        const auto result = png->writeImage(*osgImage, out);
        out.close();
        if (!result.success() || !out)
            throw std::runtime_error("PNG encoder failed for " + path + ": " + result.message());
    });
}

LdrImage readPng(const std::string& path)
{
    if (const std::string problem = regularFileProblem(path); !problem.empty())
        throw InputError("cannot read PNG " + problem);
    // libpng fed by OSG loops forever on a truncated chunk; check the structure first.
    if (const PngCheck png = checkPngStructure(path); !png.problem.empty())
        throw InputError("cannot read PNG " + path + ": " + png.problem);
    osg::ref_ptr<osg::Image> osgImage = osgDB::readRefImageFile(path);
    if (!osgImage) throw InputError("cannot read PNG " + path);
    osgImage->flipVertical();  // to top row first
    LdrImage image;
    image.width = osgImage->s();
    image.height = osgImage->t();
    const int channels = osg::Image::computeNumComponents(osgImage->getPixelFormat());
    image.rgba.resize(size_t(image.width) * image.height * 4);
    for (int row = 0; row < image.height; ++row)
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = osgImage->data(x, row);
            uint8_t* q = &image.rgba[(size_t(row) * image.width + x) * 4];
            for (int c = 0; c < 4; ++c)
                q[c] = c < channels ? p[c] : (c == 3 ? 255 : p[0]);
        }
    return image;
}

void writeExr(const std::string& path, const HdrImage& image)
{
    writeAtomically(path, [&](const std::string& tmp) {
        Imf::Header header(image.width, image.height);
        const char* names[4] = {"R", "G", "B", "A"};
        for (const char* name : names) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        Imf::FrameBuffer frame;
        const size_t xStride = 4 * sizeof(float);
        const size_t yStride = xStride * image.width;
        auto* base = const_cast<char*>(reinterpret_cast<const char*>(image.rgba.data()));
        for (int c = 0; c < 4; ++c)  // EXR's first line is the top line, as ours
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride));
        try {
            Imf::OutputFile file(tmp.c_str(), header);
            file.setFrameBuffer(frame);
            file.writePixels(image.height);
        } catch (const std::exception& e) {
            throw InputError("cannot write " + path + ": " + e.what());
        }
    });
}

HdrImage readExr(const std::string& path)
{
    if (const std::string problem = regularFileProblem(path); !problem.empty())
        throw InputError("cannot read EXR " + problem);
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        HdrImage image;
        image.width = window.max.x - window.min.x + 1;
        image.height = window.max.y - window.min.y + 1;
        image.rgba.assign(size_t(image.width) * image.height * 4, 0.0f);
        Imf::FrameBuffer frame;
        const size_t xStride = 4 * sizeof(float);
        const size_t yStride = xStride * image.width;
        char* base = reinterpret_cast<char*>(image.rgba.data()) -
                     (window.min.x * xStride + window.min.y * yStride);
        const char* names[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c)
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride,
                                              yStride, 1, 1, c == 3 ? 1.0 : 0.0));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const std::exception& e) {
        throw InputError("cannot read EXR " + path + ": " + e.what());
    }
}

}  // namespace nebula
