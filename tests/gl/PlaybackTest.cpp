// Time-evolving nebulae (issue 6): the scene clock's time is drawn as the blend of the two time
// steps around it (thesis eq. 3.2), streamed into three texture slots per nebula whatever the
// number of steps. Each test renders through SceneRenderer, as `nebula render` does.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <osg/ContextData>
#include <osg/Texture>
#include <string>

#include "GlTestSupport.h"
#include "ReflectionTestSupport.h"
#include "data/NebulaFile.h"
#include "data/NebulaGenerator.h"

namespace nebula::test {
namespace {

// Steps that differ everywhere: generator volumes of different seeds, one per step.
NebulaVolume stepVolume(int step)
{
    GeneratorParams params;
    params.seed = uint32_t(11 + step % 5);
    params.resolution = 32;
    params.octaves = 4;
    params.emissionStrength = 1.0 + 0.25 * step;
    return generateNebula(params);
}

// A file of `steps` steps at times 0, 1, 2, ... Myr; returns its path.
std::string writeEvolvingFile(const std::string& name, int steps)
{
    const std::string path = outputPath(name);
    NebulaFileMetadata metadata;
    metadata.creator = "PlaybackTest";
    for (int t = 0; t < steps; ++t) metadata.timesMyr.push_back(double(t));
    NebulaFileWriter writer(path, metadata, steps);
    for (int t = 0; t < steps; ++t) writer.writeTimeStep(t, stepVolume(t));
    writer.commit();
    return path;
}

// One step, or the voxel mean of two steps, as a single-step file (what a still nebula of that
// volume would load): from the values read back, so the only rounding is the file's own.
std::string writeStillFile(const std::string& name, const std::string& evolving, int a, int b)
{
    NebulaFileReadResult first = readNebulaFileTimeStep(evolving, a);
    NebulaFileReadResult second = readNebulaFileTimeStep(evolving, b);
    EXPECT_TRUE(first.ok() && second.ok()) << first.error << second.error;
    NebulaVolume mean = first.volume;
    for (size_t l = 0; l < mean.levels.size(); ++l) {
        auto average = [](GridF& into, const GridF& other) {
            for (size_t i = 0; i < into.values().size(); ++i)
                into.values()[i] = 0.5f * (into.values()[i] + other.values()[i]);
        };
        average(mean.levels[l].density, second.volume.levels[l].density);
        average(mean.levels[l].emission, second.volume.levels[l].emission);
        average(mean.levels[l].oiii, second.volume.levels[l].oiii);
    }
    const std::string path = outputPath(name);
    writeNebulaFile(path, mean, "PlaybackTest", "mean of two steps");
    return path;
}

// Two stars, so both the volume and the star-depth textures are blended; dustExtra: more keys
// of [nebula.dust].
std::string sceneText(const std::string& file, const std::string& dustExtra = "")
{
    return "[render]\nwidth = 48\nheight = 40\nsteps = 48\njitter = false\n"
           "[camera]\nposition = [3.0, -22.0, 4.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_deg = 35.0\n"
           "[[nebula]]\nname = \"evolving\"\nsize_pc = 10.0\ndata = \"" +
           file + "\"\n[nebula.dust]\ndensity_scale = 4.0\n" + dustExtra +
           "[nebula.emission]\noiii_strength = 0.5\n"
           "[[nebula.star]]\noffset_pc = [0.0, 0.0, 0.0]\nvisible = false\n"
           "[[nebula.star]]\noffset_pc = [2.0, -1.0, 1.5]\nluminosity_lsun = 3000.0\n"
           "visible = false\n";
}

double peak(const HdrImage& image)
{
    double p = 0.0;
    for (size_t i = 0; i < image.rgba.size(); ++i)
        if (i % 4 != 3) p = std::max(p, double(image.rgba[i]));
    return p;
}

double maxDifference(const HdrImage& a, const HdrImage& b)
{
    double worst = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, double(std::fabs(a.rgba[i] - b.rgba[i])));
    return worst;
}

double relativeRmse(const HdrImage& a, const HdrImage& reference)
{
    double error = 0.0, norm = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        error += (a.rgba[i] - reference.rgba[i]) * double(a.rgba[i] - reference.rgba[i]);
        norm += reference.rgba[i] * double(reference.rgba[i]);
    }
    return std::sqrt(error / norm);
}

HdrImage renderAt(SceneRenderer& renderer, double timeMyr)
{
    renderer.setFixedClockTime(timeMyr);
    return renderer.render(0).hdr;
}

// Streams (never waits) until the frame shows `timeMyr`'s own steps; `frame` is the last frame
// drawn. False (with a failure added) when that took longer than kWaitTimeout.
bool streamUntilShown(SceneRenderer& renderer, double timeMyr, HdrImage& frame)
{
    renderer.setExactTime(false);
    renderer.setFixedClockTime(timeMyr);
    const NebulaPlayback& playback = *renderer.playback().nebulae().front();
    const auto shown = [&] {
        const TimeBracket bracket = playback.shown();
        const double t = bracket.lower + bracket.blend * (bracket.upper - bracket.lower);
        return std::fabs(t - timeMyr) < 1e-9;
    };
    renderer.renderFrame(0);
    // The prefetcher runs at nice 19: leave it the CPU a real frame's wait would.
    const bool ok = waitUntil(
        "time " + std::to_string(timeMyr) + " Myr is shown", shown,
        [&] { renderer.renderFrame(0); }, std::chrono::milliseconds(5));
    // Shown now; after held frames, one more frame so that the image is drawn with it.
    if (ok && playback.stats().framesHeld != 0) renderer.renderFrame(0);
    frame = renderer.readFrame().hdr;
    return ok;
}

TEST(Playback, OnAStepTheFrameIsThatStepsStillRender)
{
    ASSERT_TRUE(haveGlContext());
    const std::string evolving = writeEvolvingFile("evolving4.h5", 4);
    SceneRenderer playing(sceneFromText(sceneText(evolving)), testTableSource());
    ASSERT_FALSE(playing.playback().empty());
    for (int step : {0, 2, 3}) {
        const HdrImage played = renderAt(playing, double(step));
        const std::string still = writeStillFile("still_step.h5", evolving, step, step);
        const HdrImage reference = renderHdr(sceneFromText(sceneText(still)));
        // Blend 0 is mix(a, b, 0) = a exactly, the textures hold the same rounded texels and the
        // sweep is the same code: only the blending program differs from the still one, and
        // its compiled arithmetic may differ in the last bit.
        EXPECT_LE(maxDifference(played, reference), 1e-6 * peak(reference)) << "step " << step;
    }
}

// With multiple scattering its passes follow time too (MultipleScatteringPlayback): on a step
// the frame is again that step's still render (with the passes left at step 0: 1.6e-2 and
// 2.9e-2 of peak off at steps 2 and 3, measured), and streaming reaches the same frame.
TEST(Playback, OnAStepMultipleScatteringIsThatStepsToo)
{
    ASSERT_TRUE(haveGlContext());
    const std::string evolving = writeEvolvingFile("evolving4.h5", 4);
    const std::string ms = "multiple_scattering = true\n";
    SceneRenderer playing(sceneFromText(sceneText(evolving, ms)), testTableSource());
    for (int step : {2, 0, 3}) {
        const HdrImage played = renderAt(playing, double(step));
        const std::string still = writeStillFile("still_step_ms.h5", evolving, step, step);
        const HdrImage reference = renderHdr(sceneFromText(sceneText(still, ms)));
        EXPECT_LE(maxDifference(played, reference), 1e-6 * peak(reference)) << "step " << step;
        std::cout << "[ PLAYBACK ] multiple scattering at step " << step << ": max difference "
                  << maxDifference(played, reference) / peak(reference) << " of peak\n";
    }
    // Streaming to step 1: the passes arrive in the background; a few frames later the frame
    // equals the exact one.
    SceneRenderer streaming(sceneFromText(sceneText(evolving, ms)), testTableSource());
    const HdrImage exact = renderAt(playing, 1.0);
    HdrImage streamed;
    ASSERT_TRUE(streamUntilShown(streaming, 1.0, streamed));
    // The step's transport solve runs at nice 19 on the cores the frames leave: with a build or
    // a sanitizer run beside it, 60 s were not enough (it starved; alone it takes a few seconds).
    // The deadline is longer; what must hold at its end is not.
    waitUntil(
        "the streamed frame equals the exact one",
        [&] { return maxDifference(streamed, exact) <= 1e-6 * peak(exact); },
        [&] { streamed = streaming.render(0).hdr; }, std::chrono::milliseconds(5),
        std::chrono::seconds(300));
    EXPECT_LE(maxDifference(streamed, exact), 1e-6 * peak(exact));
}

TEST(Playback, HalfwayTheFrameIsTheRenderOfTheAveragedVolume)
{
    ASSERT_TRUE(haveGlContext());
    const std::string evolving = writeEvolvingFile("evolving4.h5", 4);
    SceneRenderer playing(sceneFromText(sceneText(evolving)), testTableSource());
    const HdrImage played = renderAt(playing, 1.5);
    const std::string mean = writeStillFile("still_mean.h5", evolving, 1, 2);
    const HdrImage reference = renderHdr(sceneFromText(sceneText(mean)));
    const HdrImage step1 = renderAt(playing, 1.0);
    const double error = relativeRmse(played, reference);
    // Where the blend can differ from the averaged volume: (1) the mean file rounds the mean
    // to half precision again (2^-11 relative), (2) the star light: the blend mixes the two
    // steps' optical depths tau, the reference sweeps the mean density. tau is a line integral
    // of density, linear in it, and so is the sweep except where its interpolation clamps to
    // the neighbours' range (illumination.h); (3) the emission, rho and tau blends are exact.
    // Measured 1.1e-4 on llvmpipe; the bound leaves 9x for other rasterisers. A step itself
    // differs from the mean by 26 % (the check below), so the bound is 250x tighter than the
    // change it measures.
    EXPECT_LE(error, 1e-3);
    EXPECT_GT(relativeRmse(step1, reference), 0.1);
    std::cout << "[ PLAYBACK ] halfway vs averaged volume: relative RMSE " << error
              << "; step 1 vs averaged " << relativeRmse(step1, reference) << "\n";
}

// GPU bytes of every texture OSG has allocated in the test context.
size_t texturePoolBytes()
{
    return osg::get<osg::TextureObjectManager>(0)->getCurrTexturePoolSize();
}

// Plays all steps forward at one step per two frames, streaming; returns the pool's growth
// once the three slots exist.
struct PlayedThrough {
    size_t poolGrowth = 0;
    size_t residentBytes = 0;
    int stepsUploaded = 0;
    int framesHeld = 0;
};

PlayedThrough playThrough(const std::string& file, int steps)
{
    SceneRenderer renderer(sceneFromText(sceneText(file)), testTableSource());
    renderer.setExactTime(false);
    const NebulaPlayback& playback = *renderer.playback().nebulae().front();
    size_t afterWarmUp = 0;
    const int frames = 2 * steps + 8;
    for (int frame = 0; frame < frames; ++frame) {
        const double t = std::min(double(steps - 1), 0.5 * frame);
        renderer.setFixedClockTime(t);
        renderer.renderFrame(0);
        // Give the prefetcher time to read ahead, as a real frame (tens of ms) would.
        const int due = std::min(steps - 1, frame / 2 + 2);  // step 0 is never uploaded
        waitUntil(
            std::to_string(due) + " steps uploaded by frame " + std::to_string(frame),
            [&] { return playback.stats().stepsUploaded >= due; },
            // Frames move uploads on and take in what is prepared.
            [&] { renderer.renderFrame(0); }, std::chrono::milliseconds(2));
        if (frame == 4) afterWarmUp = texturePoolBytes();
    }
    PlayedThrough result;
    result.poolGrowth = texturePoolBytes() - afterWarmUp;
    result.residentBytes = playback.stats().residentBytes;
    result.stepsUploaded = playback.stats().stepsUploaded;
    result.framesHeld = playback.stats().framesHeld;
    return result;
}

TEST(Playback, GpuMemoryDoesNotGrowWithTheNumberOfSteps)
{
    ASSERT_TRUE(haveGlContext());
    const PlayedThrough many = playThrough(writeEvolvingFile("evolving40.h5", 40), 40);
    const PlayedThrough two = playThrough(writeEvolvingFile("evolving2.h5", 2), 2);
    // Every step went through the slots (step 0 is in the drawable's own textures).
    EXPECT_GE(many.stepsUploaded, 39);
    // OSG's count of allocated texture bytes in the context did not move while 40 steps
    // streamed through: the slots are reused, not reallocated.
    EXPECT_EQ(many.poolGrowth, 0u);
    EXPECT_EQ(two.poolGrowth, 0u);
    // Same footprint for 40 steps as for 2: three slots of a 32^3 RGBA volume and RGB star
    // depths.
    EXPECT_EQ(many.residentBytes, two.residentBytes);
    const size_t texel = preferredVolumeTextureFormat() == VolumeTextureFormat::Half ? 2 : 4;
    EXPECT_EQ(many.residentBytes, 3u * 32 * 32 * 32 * (4 + 3) * texel);
    std::cout << "[ PLAYBACK ] 40 steps: " << many.stepsUploaded << " uploaded, " << many.framesHeld
              << " frames held, resident " << many.residentBytes << " bytes\n";
}

TEST(Playback, StreamingForwardBackwardAndScrubbingEndsOnTheExactFrame)
{
    ASSERT_TRUE(haveGlContext());
    const std::string evolving = writeEvolvingFile("evolving8.h5", 8);
    const Scene scene = sceneFromText(sceneText(evolving));
    SceneRenderer exact(scene, testTableSource());
    SceneRenderer streaming(scene, testTableSource());
    // Forward, then backward, then jumps both ways (scrubbing).
    for (double t : {0.5, 1.25, 2.0, 1.5, 0.75, 6.5, 3.25, 7.0, 0.0}) {
        HdrImage streamed;
        ASSERT_TRUE(streamUntilShown(streaming, t, streamed))
            << "time " << t << " never became resident";
        // The streamed slots hold the same texels as the waited-for ones.
        EXPECT_EQ(maxDifference(streamed, renderAt(exact, t)), 0.0) << "time " << t;
    }
}

TEST(Playback, AFrameNeverShowsAStepThatIsStillUploading)
{
    ASSERT_TRUE(haveGlContext());
    const std::string evolving = writeEvolvingFile("evolving8.h5", 8);
    SceneRenderer renderer(sceneFromText(sceneText(evolving)), testTableSource());
    // A budget of one slice a frame: a 32^3 step takes 32 frames to upload.
    renderer.playback().uploader()->setBytesPerFrame(1);
    const HdrImage before = renderAt(renderer, 0.0);
    renderer.setExactTime(false);
    renderer.setFixedClockTime(5.5);  // a scrub to steps 5 and 6: nothing of them is resident
    const NebulaPlayback& playback = *renderer.playback().nebulae().front();
    const auto bothShown = [&] {
        return playback.shown().lower == 5 && playback.shown().upper == 6;
    };
    int frames = 0;  // drawn before both were shown
    const bool arrived = waitUntil(
        "steps 5 and 6 are shown", bothShown,
        [&] {
            const HdrImage frame = renderer.render(0).hdr;
            if (bothShown()) return;
            // Until both are in, frames show step 0 (still resident), then step 5 alone (held).
            const TimeBracket shown = playback.shown();
            if (shown.lower == 0)
                EXPECT_EQ(maxDifference(frame, before), 0.0) << "frame " << frames;
            else
                EXPECT_EQ(shown.lower, shown.upper) << "frame " << frames;
            ++frames;
        },
        std::chrono::milliseconds(1));
    EXPECT_TRUE(arrived);
    EXPECT_GE(frames, 32);  // the budget really spread the upload over frames
    EXPECT_GT(playback.stats().framesHeld, 0);
}

TEST(Playback, AnImpostorFollowsTheNebulasTime)
{
    ASSERT_TRUE(haveGlContext());
    const std::string evolving = writeEvolvingFile("evolving4.h5", 4);
    // 25 px across at this distance: below [lod]'s default 48 px, drawn as an impostor only.
    const Scene scene = sceneFromText(sceneText(evolving) + "[lod]\n");
    SceneRenderer playing(scene, testTableSource());
    const HdrImage atStart = renderAt(playing, 0.0);
    ASSERT_EQ(playing.impostors()->lastFrame().impostor, 1);
    ASSERT_EQ(playing.impostors()->lastFrame().full, 0);
    const HdrImage later = renderAt(playing, 2.5);
    EXPECT_GE(playing.impostors()->lastFrame().captures, 1);  // re-made for the new time
    EXPECT_GT(maxDifference(later, atStart), 0.05 * peak(atStart));
    // The same as an impostor made at that time from the start: the coarse level streamed and
    // blended like the full one, nothing left of the first capture.
    SceneRenderer fresh(scene, testTableSource());
    EXPECT_EQ(maxDifference(later, renderAt(fresh, 2.5)), 0.0);
    // The same time again: nothing to re-make.
    renderAt(playing, 2.5);
    EXPECT_EQ(playing.impostors()->lastFrame().captures, 0);
}

// Streaming under [lod], a nebula seen only as its impostor keeps no full-resolution slots (its
// GPU memory is its impostor's); near, they come back and the frame reaches exactly what an
// offline frame from there shows.
TEST(Playback, AFarEvolvingNebulaHoldsNoFullResolutionSlots)
{
    ASSERT_TRUE(haveGlContext());
    const std::string evolving = writeEvolvingFile("evolving4.h5", 4);
    // Below 48 px from the scene's camera: an impostor; no preloading margin.
    const Scene scene = sceneFromText(sceneText(evolving) + "[lod]\npreload_px = 0.0\n");
    SceneRenderer playing(scene, testTableSource());
    playing.setExactTime(false);
    playing.setFixedClockTime(1.5);
    const NebulaPlayback& full = *playing.playback().nebulae().front();
    for (int frame = 0; frame < 4; ++frame) playing.renderFrame(0);
    EXPECT_TRUE(full.suspended());
    EXPECT_EQ(full.stats().residentBytes, 0u);
    EXPECT_EQ(playing.impostors()->lastFrame().full, 0);

    // Five times nearer: ~125 px, drawn in full.
    CameraPose nearPose = cameraPoseAtFrame(scene, 0);
    nearPose.eye = nearPose.lookAt + 0.2 * (nearPose.eye - nearPose.lookAt);
    SceneRenderer exact(scene, testTableSource());
    exact.setFixedClockTime(1.5);
    exact.renderFrame(0, nearPose);
    const HdrImage reference = exact.readFrame().hdr;
    HdrImage streamed;
    const auto nearFrame = [&] {
        playing.renderFrame(0, nearPose);
        streamed = playing.readFrame().hdr;
    };
    nearFrame();
    // The first near frame still follows the last far one (it was not wanted in full then).
    waitUntil(
        "the near frame streamed equals the offline one",
        [&] {
            return !full.suspended() &&
                   maxDifference(streamed, reference) <= 1e-6 * peak(reference);
        },
        nearFrame, std::chrono::milliseconds(5));  // the nice-19 reader
    EXPECT_FALSE(full.suspended());
    EXPECT_GT(full.stats().residentBytes, 0u);
    EXPECT_EQ(playing.impostors()->lastFrame().full, 1);
    EXPECT_LE(maxDifference(streamed, reference), 1e-6 * peak(reference));
}

TEST(Playback, AStepThatCannotBeReadIsAnErrorNamingTheFileNotACrash)
{
    ASSERT_TRUE(haveGlContext());
    // Step 2 holds a NaN: the file opens (its layout is fine) and steps 0, 1 and 3 play.
    const std::string path = outputPath("evolving_bad_step.h5");
    {
        NebulaFileMetadata metadata;
        metadata.creator = "PlaybackTest";
        metadata.timesMyr = {0.0, 1.0, 2.0, 3.0};
        NebulaFileWriter writer(path, metadata, 4);
        for (int t = 0; t < 4; ++t) {
            NebulaVolume volume = stepVolume(t);
            if (t == 2) volume.levels.front().density.values()[100] = std::nanf("");
            writer.writeTimeStep(t, volume);
        }
        writer.commit();
    }
    SceneRenderer renderer(sceneFromText(sceneText(path)), testTableSource());
    EXPECT_NO_THROW(renderAt(renderer, 1.0));
    try {
        renderAt(renderer, 2.5);
        ADD_FAILURE() << "no error for the bad step";
    } catch (const SceneDataError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("evolving_bad_step.h5"), std::string::npos) << message;
        EXPECT_NE(message.find("/level_32/density"), std::string::npos) << message;
        EXPECT_NE(message.find("nan"), std::string::npos) << message;
    }
    // Streaming never throws: the error is reported and the frames keep the last good steps.
    SceneRenderer streaming(sceneFromText(sceneText(path)), testTableSource());
    HdrImage shown;
    EXPECT_TRUE(streamUntilShown(streaming, 1.0, shown));
    streaming.setFixedClockTime(2.5);
    const NebulaPlayback& playback = *streaming.playback().nebulae().front();
    waitUntil(
        "the bad step is reported", [&] { return !playback.error().empty(); },
        [&] { EXPECT_NO_THROW(streaming.renderFrame(0)); }, std::chrono::milliseconds(5));
    EXPECT_NE(playback.error().find("evolving_bad_step.h5"), std::string::npos);
    EXPECT_NO_THROW(streaming.renderFrame(0));
    EXPECT_NE(playback.shown().lower, 2);
    EXPECT_NE(playback.shown().upper, 2);
}

}  // namespace
}  // namespace nebula::test
