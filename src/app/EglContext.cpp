#include "app/EglContext.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace nebula {

namespace {

struct Candidate {
    std::string name;
    EGLDisplay display;
};

bool hasExtension(const char* list, const char* name)
{
    if (!list) return false;
    const size_t length = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += length)
        if ((p == list || p[-1] == ' ') && (p[length] == ' ' || p[length] == '\0')) return true;
    return false;
}

// NEBULA_EGL_DEVICE=N: only EGL device N (eglQueryDevicesEXT's order), no fallback. A render
// farm's task on a multi-GPU node names its GPU this way (EGL ignores CUDA_VISIBLE_DEVICES), and
// must fail rather than render for hours on the CPU when that GPU is not there. "" when unset.
std::string requestedDevice(int& index)
{
    const char* text = std::getenv("NEBULA_EGL_DEVICE");
    if (!text || !*text) return "";
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (*end != '\0' || value < 0 || value > 7)
        return std::string("NEBULA_EGL_DEVICE=") + text + ": expected a device number 0-7";
    index = int(value);
    return "ok";
}

std::vector<Candidate> candidateDisplays(std::string& error)
{
    std::vector<Candidate> result;
    int wanted = -1;
    const std::string request = requestedDevice(wanted);
    if (!request.empty() && request != "ok") {
        error = request;
        return result;
    }
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    EGLint count = 0;
    if (getPlatformDisplay && hasExtension(clientExtensions, "EGL_EXT_platform_device")) {
        auto queryDevices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        EGLDeviceEXT devices[8];
        if (queryDevices && queryDevices(8, devices, &count) && count > 0) {
            for (EGLint i = 0; i < count; ++i) {
                if (wanted >= 0 && i != wanted) continue;
                EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                if (d != EGL_NO_DISPLAY) result.push_back({"EGL device " + std::to_string(i), d});
            }
        }
    }
    if (wanted >= 0) {
        if (result.empty())
            error = "NEBULA_EGL_DEVICE=" + std::to_string(wanted) + ": there are " +
                    std::to_string(count) + " EGL device(s), numbered from 0";
        return result;
    }
    if (getPlatformDisplay && hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        EGLDisplay d =
            getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d != EGL_NO_DISPLAY) result.push_back({"Mesa surfaceless", d});
    }
    EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (d != EGL_NO_DISPLAY) result.push_back({"EGL default display", d});
    return result;
}

EGLContext createCompatibilityContext(EGLDisplay display, EGLConfig config)
{
    // Newest first: Mesa and NVIDIA give 4.x compatibility; 3.3 is the floor our shaders need.
    const EGLint versions[][2] = {{4, 5}, {4, 0}, {3, 3}};
    for (const auto& v : versions) {
        const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     v[0],
                                     EGL_CONTEXT_MINOR_VERSION,
                                     v[1],
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                     EGL_NONE};
        EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
        if (context != EGL_NO_CONTEXT) return context;
    }
    return EGL_NO_CONTEXT;
}

}  // namespace

std::unique_ptr<EglContext> EglContext::create(std::string& error)
{
    std::string tried;
    std::vector<Candidate> candidates = candidateDisplays(error);
    if (!error.empty()) return nullptr;
    for (const Candidate& candidate : candidates) {
        EGLint major = 0, minor = 0;
        if (!eglInitialize(candidate.display, &major, &minor)) {
            tried += std::string(tried.empty() ? "" : ", ") + candidate.name + " (no init)";
            continue;
        }
        if (!eglBindAPI(EGL_OPENGL_API)) {
            tried += std::string(tried.empty() ? "" : ", ") + candidate.name + " (no desktop GL)";
            eglTerminate(candidate.display);
            continue;
        }
        const char* extensions = eglQueryString(candidate.display, EGL_EXTENSIONS);
        const bool surfaceless = hasExtension(extensions, "EGL_KHR_surfaceless_context");
        const bool noConfig = hasExtension(extensions, "EGL_KHR_no_config_context");

        EGLConfig config = EGL_NO_CONFIG_KHR;
        if (!surfaceless || !noConfig) {
            const EGLint configAttributes[] = {EGL_SURFACE_TYPE,
                                               EGL_PBUFFER_BIT,
                                               EGL_RENDERABLE_TYPE,
                                               EGL_OPENGL_BIT,
                                               EGL_RED_SIZE,
                                               8,
                                               EGL_GREEN_SIZE,
                                               8,
                                               EGL_BLUE_SIZE,
                                               8,
                                               EGL_NONE};
            EGLint count = 0;
            if (!eglChooseConfig(candidate.display, configAttributes, &config, 1, &count) ||
                count == 0) {
                tried += std::string(tried.empty() ? "" : ", ") + candidate.name + " (no config)";
                eglTerminate(candidate.display);
                continue;
            }
        }
        EGLContext context = createCompatibilityContext(candidate.display, config);
        if (context == EGL_NO_CONTEXT) {
            tried += std::string(tried.empty() ? "" : ", ") + candidate.name +
                     " (no GL 3.3+ compatibility context)";
            eglTerminate(candidate.display);
            continue;
        }
        EGLSurface surface = EGL_NO_SURFACE;
        if (!surfaceless) {
            const EGLint pbufferAttributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
            surface = eglCreatePbufferSurface(candidate.display, config, pbufferAttributes);
        }
        if (!eglMakeCurrent(candidate.display, surface, surface, context)) {
            tried += std::string(tried.empty() ? "" : ", ") + candidate.name + " (make current)";
            eglDestroyContext(candidate.display, context);
            eglTerminate(candidate.display);
            continue;
        }
        std::unique_ptr<EglContext> result(new EglContext);
        result->_display = candidate.display;
        result->_context = context;
        result->_surface = surface;
        const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
        result->_description = std::string(candidate.name) + ", " +
                               (renderer ? renderer : "unknown renderer") + ", OpenGL " +
                               (version ? version : "unknown");
        return result;
    }
    error = "no OpenGL context could be created through EGL (tried: " +
            (tried.empty() ? std::string("no EGL display at all") : tried) +
            "); install libegl1 and libgl1-mesa-dri (Mesa llvmpipe) or an NVIDIA driver";
    return nullptr;
}

EglContext::~EglContext()
{
    if (!_display) return;
    eglMakeCurrent(_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (_surface) eglDestroySurface(_display, _surface);
    if (_context) eglDestroyContext(_display, _context);
    eglTerminate(_display);
}

}  // namespace nebula
