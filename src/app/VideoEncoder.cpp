#include "app/VideoEncoder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "app/ExitCodes.h"
#include "data/TemporaryFiles.h"

namespace nebula {

namespace {

std::vector<std::string> codecArguments(const std::string& codec)
{
    // Quality-first defaults for films cut later: visually lossless CRF, not a streaming bitrate.
    if (codec == "h264")
        return {"-c:v", "libx264",  "-preset", "medium",    "-crf",
                "16",   "-pix_fmt", "yuv420p", "-movflags", "+faststart"};
    if (codec == "hevc")
        return {"-c:v",     "libx265", "-preset", "medium", "-crf",      "18",
                "-pix_fmt", "yuv420p", "-tag:v",  "hvc1",   "-movflags", "+faststart"};
    // ProRes 422 HQ: the usual intermediate of editing suites.
    return {"-c:v", "prores_ks", "-profile:v", "3", "-pix_fmt", "yuv422p10le"};
}

std::string formatRate(double fps)
{
    std::ostringstream out;
    out.precision(12);
    out << fps;
    return out.str();
}

// Runs argv, returns its exit status (or 128 + signal); what it printed on stdout and stderr
// goes to `output`. The child dies with this process (PR_SET_PDEATHSIG): a SIGTERM to nebula
// must not leave an encoder writing behind it.
int runChild(const std::vector<std::string>& argv, std::string& output)
{
    int pipeFds[2];
    if (::pipe2(pipeFds, O_CLOEXEC) != 0)
        throw InputError(std::string("cannot run ffmpeg: ") + std::strerror(errno));
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw InputError(std::string("cannot run ffmpeg: ") + std::strerror(errno));
    if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent) ::_exit(127);
        ::dup2(pipeFds[1], STDOUT_FILENO);
        ::dup2(pipeFds[1], STDERR_FILENO);
        std::vector<char*> args;
        for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        ::execvp(args[0], args.data());
        const char* message = "cannot start ffmpeg: not found on PATH\n";
        [[maybe_unused]] ssize_t ignored = ::write(STDERR_FILENO, message, std::strlen(message));
        ::_exit(127);
    }
    ::close(pipeFds[1]);
    char buffer[4096];
    for (;;) {
        const ssize_t n = ::read(pipeFds[0], buffer, sizeof buffer);
        if (n > 0) {
            output.append(buffer, size_t(n));
            if (output.size() > (1u << 20))
                output.erase(0, output.size() - (1u << 19));  // keep the end
        } else if (n == 0 || errno != EINTR) {
            break;
        }
    }
    ::close(pipeFds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// The last `count` non-empty lines of `text`, joined by " | " for a one-line message.
std::string lastLines(const std::string& text, size_t count)
{
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(line);
    std::string out;
    for (size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i)
        out += (out.empty() ? "" : " | ") + lines[i];
    return out;
}

}  // namespace

std::string videoRequestProblem(const VideoRequest& request)
{
    if (request.codec != "h264" && request.codec != "hevc" && request.codec != "prores")
        return "--video-codec: expected h264, hevc or prores, got '" + request.codec + "'";
    const std::string ext = std::filesystem::path(request.outputPath).extension().string();
    if (request.codec == "prores" ? ext != ".mov"
                                  : (ext != ".mp4" && ext != ".mov" && ext != ".mkv"))
        return "--video " + request.outputPath + ": " +
               (request.codec == "prores"
                    ? "prores goes into a .mov file"
                    : "expected a .mp4, .mov or .mkv file for " + request.codec);
    if (!(request.framesPerSecond > 0.0) || !std::isfinite(request.framesPerSecond))
        return "frames per second must be > 0";
    return "";
}

void encodeVideo(const VideoRequest& request)
{
    if (const std::string problem = videoRequestProblem(request); !problem.empty())
        throw InputError(problem);
    if (request.frameCount < 1) throw InputError("--video: no frames to encode");
    writeAtomically(request.outputPath, [&](const std::string& tmp) {
        std::vector<std::string> argv = {
            "ffmpeg",
            "-nostdin",
            "-hide_banner",
            "-loglevel",
            "error",
            "-y",
            "-framerate",
            formatRate(request.framesPerSecond),
            "-start_number",
            std::to_string(request.firstFrame),
            "-i",
            request.framePattern,
            "-frames:v",
            std::to_string(request.frameCount),
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2,scale=out_color_matrix=bt709:out_range=tv",
            "-colorspace",
            "bt709",
            "-color_primaries",
            "bt709",
            "-color_trc",
            "bt709",
            "-color_range",
            "tv"};
        for (const std::string& a : codecArguments(request.codec)) argv.push_back(a);
        argv.push_back(tmp);
        std::string output;
        const int status = runChild(argv, output);
        if (status == 127 && output.find("cannot start ffmpeg") != std::string::npos)
            throw InputError("--video: ffmpeg is not installed (tools/install-deps installs it)");
        if (status != 0)
            throw InputError("--video: ffmpeg failed (exit " + std::to_string(status) +
                             ") encoding " + request.framePattern + ": " + lastLines(output, 4));
    });
}

}  // namespace nebula
