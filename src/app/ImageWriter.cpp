#include "app/ImageWriter.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <osg/Image>
#include <osgDB/ReadFile>
#include <osgDB/Registry>

#include "app/ExitCodes.h"
#include "data/InputFile.h"
#include "data/PngCheck.h"
#include "data/TemporaryFiles.h"

namespace nebula {

namespace fs = std::filesystem;

void ensureWritableDirectory(const std::string& directory)
{
    std::error_code ec;
    fs::create_directories(directory, ec);
    if (ec) throw InputError("cannot create output folder " + directory + ": " + ec.message());
    if (!fs::is_directory(directory))
        throw InputError("output path " + directory + " is not a folder");
    if (::access(directory.c_str(), W_OK | X_OK) != 0)
        throw InputError("output folder " + directory +
                         " is not writable: " + std::strerror(errno));
    // What an interrupted or killed earlier run left here (a later run is where that is seen).
    for (const std::string& stale : removeStaleTemporaries(directory))
        std::cerr << "[nebula] removed " << stale << ", left by a process that no longer runs\n";
}

void writePng(const std::string& path, const LdrImage& image, bool withAlpha)
{
    osgDB::ReaderWriter* png = osgDB::Registry::instance()->getReaderWriterForExtension("png");
    if (!png) throw std::runtime_error("OSG's png plugin (osgdb_png) is not installed");
    // OSG images start at the bottom row; ours at the top.
    osg::ref_ptr<osg::Image> osgImage = new osg::Image;
    const int channels = withAlpha ? 4 : 3;
    osgImage->allocateImage(image.width, image.height, 1, withAlpha ? GL_RGBA : GL_RGB,
                            GL_UNSIGNED_BYTE);
    for (int row = 0; row < image.height; ++row) {
        const uint8_t* from = &image.rgba[size_t(row) * image.width * 4];
        uint8_t* to = osgImage->data(0, image.height - 1 - row);
        for (int x = 0; x < image.width; ++x)
            std::memcpy(to + size_t(x) * channels, from + size_t(x) * 4, size_t(channels));
    }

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
            for (int c = 0; c < 4; ++c) q[c] = c < channels ? p[c] : (c == 3 ? 255 : p[0]);
        }
    return image;
}

namespace {

Imath::M44f toImath(const glm::dmat4& m)
{
    // glm's column-vector matrix has the memory layout of Imath's row-vector one (ExrCamera.h).
    Imath::M44f out;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) out[i][j] = float(m[i][j]);
    return out;
}

void addFrameAttributes(Imf::Header& header, const ExrFrameInfo& info)
{
    Imf::addWorldToCamera(header, toImath(info.worldToCamera));
    if (info.worldToNdc) Imf::addWorldToNDC(header, toImath(*info.worldToNdc));
    if (!info.projection.empty())
        header.insert("nebulaProjection", Imf::StringAttribute(info.projection));
    if (info.exposureStops)
        header.insert("nebulaExposureStops", Imf::DoubleAttribute(*info.exposureStops));
    if (!info.stereo.empty()) header.insert("nebulaStereo", Imf::StringAttribute(info.stereo));
    // Imf::Rational(double) finds the nearest small fraction: 30/1, 24000/1001 for 23.976...
    const Imf::Rational rate(info.framesPerSecond);
    Imf::addFramesPerSecond(header, rate);
    header.insert("nebulaFrame", Imf::IntAttribute(info.frame));
    header.insert("nebulaTimeSeconds", Imf::DoubleAttribute(info.timeSeconds));
    if (info.clockMyr) header.insert("nebulaClockMyr", Imf::DoubleAttribute(*info.clockMyr));
    header.insert("nebulaScene", Imf::StringAttribute(info.scene));
    header.insert("nebulaCommand", Imf::StringAttribute(info.command));
}

}  // namespace

void writeExr(const std::string& path, const HdrImage& image, const ExrFrameInfo* info)
{
    writeAtomically(path, [&](const std::string& tmp) {
        Imf::Header header(image.width, image.height);
        Imf::addChromaticities(header, Imf::Chromaticities());  // Rec.709 primaries, D65 white
        header.insert("nebulaBands",
                      Imf::StringAttribute("R, G, B: radiance at 700, 549.45, 440 nm, shown as the "
                                           "linear Rec.709 primaries"));
        if (info) addFrameAttributes(header, *info);
        const char* names[4] = {"R", "G", "B", "A"};
        for (const char* name : names) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        Imf::FrameBuffer frame;
        const size_t xStride = 4 * sizeof(float);
        const size_t yStride = xStride * image.width;
        auto* base = const_cast<char*>(reinterpret_cast<const char*>(image.rgba.data()));
        for (int c = 0; c < 4; ++c)  // EXR's first line is the top line, as ours
            frame.insert(names[c],
                         Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride));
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
