#include "render/stream/ScenePlayback.h"

#include <algorithm>
#include <stdexcept>

#include "data/NebulaFile.h"
#include "render/volume/LevelTexels.h"
#include "scene/NebulaOptics.h"

namespace nebula {

namespace {

ClockRange dataRangeOf(const BuiltScene& built, const Scene& scene)
{
    bool any = false;
    ClockRange range;
    for (size_t i = 0; i < built.nebulae.size(); ++i) {
        const NebulaNode& node = built.nebulae[i];
        if (!node.evolves()) continue;
        const double offset = scene.nebulae[i].timeOffsetMyr;
        const double begin = node.stepTimesMyr.front() - offset;
        const double end = node.stepTimesMyr.back() - offset;
        range.beginMyr = any ? std::min(range.beginMyr, begin) : begin;
        range.endMyr = any ? std::max(range.endMyr, end) : end;
        any = true;
    }
    return range;
}

}  // namespace

PrepareTimeStep nebulaFileTimeSteps(const std::string& path, int resolution,
                                    const NebulaSettings& settings, VolumeTextureFormat format)
{
    return [=](int step) {
        NebulaFileReadResult read = readNebulaFileLevel(path, step, resolution);
        if (!read.ok())
            throw std::runtime_error(settings.dataLocation.empty()
                                         ? read.error
                                         : settings.dataLocation + ": " + read.error);
        PreparedTimeStep prepared =
            levelTexels(read.volume.levels.front(), settings, format, backgroundSweepThreads());
        prepared.step = step;
        return prepared;
    };
}

ScenePlayback::ScenePlayback(BuiltScene& built, const Scene& scene, VolumeTextureFormat format,
                             size_t uploadBytesPerFrame)
    : _uploader(new TimeStepUploader(uploadBytesPerFrame)),
      _dataRange(dataRangeOf(built, scene)),
      _clock(scene.clock, _dataRange),
      _framesPerSecond(scene.animation.framesPerSecond)
{
    for (size_t i = 0; i < built.nebulae.size(); ++i) {
        NebulaNode& node = built.nebulae[i];
        if (!node.evolves()) continue;
        const NebulaSettings& settings = scene.nebulae[i];
        PlaybackSource source;
        source.name = settings.name;
        source.timesMyr = node.stepTimesMyr;
        source.resolution = node.volume->finest().resolution();
        const bool reflection = settings.opticsModel == OpticsModel::ReflectionEmission;
        source.volumeChannels = reflection ? 4 : 2;
        source.starDepths = reflection && node.transmittance.size() >= 2;
        source.format = format;
        source.prepare = nebulaFileTimeSteps(node.dataPath, source.resolution, settings, format);
        source.initialStep = 0;
        auto playback =
            std::make_unique<NebulaPlayback>(std::move(source), node.drawable, _uploader);
        for (const osg::ref_ptr<StarField>& field : built.starFields)
            playback->addStarField(field, i);
        _nebulae.push_back(std::move(playback));
        _offsetsMyr.push_back(settings.timeOffsetMyr);
        _sceneIndex.push_back(i);
        _multipleScattering.push_back(node.multipleScattering
                                          ? std::make_unique<MultipleScatteringPlayback>(
                                                node.multipleScattering, node.dataPath, settings)
                                          : nullptr);
    }
    if (!_nebulae.empty()) built.root->insertChild(0, _uploader.get());
}

double ScenePlayback::clockTimeAtFrame(int frame) const
{
    return _clock.timeAtFrame(frame, _framesPerSecond);
}

void ScenePlayback::followImpostors(const BuiltScene& built, const Scene& scene,
                                    ImpostorManager& impostors, VolumeTextureFormat format)
{
    _impostors = &impostors;
    for (size_t k = 0; k < _nebulae.size(); ++k) {
        const size_t i = _sceneIndex[k];
        const NebulaNode& node = built.nebulae[i];
        auto* transform = dynamic_cast<osg::Group*>(impostors.nebula(i).coarse.get());
        osg::ref_ptr<NebulaDrawable> drawable =
            transform && transform->getNumChildren() > 0
                ? dynamic_cast<NebulaDrawable*>(transform->getChild(0))
                : nullptr;
        if (!drawable || !drawable->blendsTimeSteps())
            throw std::logic_error(
                "ScenePlayback: an evolving nebula's impostor does not blend steps");
        PlaybackSource source = _nebulae[k]->source();
        source.name += " (impostor)";
        source.resolution = impostorLevel(node, scene.lod).resolution();
        source.prepare =
            nebulaFileTimeSteps(node.dataPath, source.resolution, scene.nebulae[i], format);
        FollowedImpostor followed;
        followed.coarse = std::make_unique<NebulaPlayback>(std::move(source), drawable, _uploader);
        followed.sceneIndex = i;
        followed.offsetMyr = _offsetsMyr[k];
        followed.shown = followed.coarse->shown();
        _impostorPlaybacks.push_back(std::move(followed));
    }
}

void ScenePlayback::setClockTime(double clockMyr, bool exact)
{
    auto advance = [exact](NebulaPlayback& playback, double timeMyr) {
        if (exact)
            playback.updateExact(timeMyr);
        else
            playback.update(timeMyr);
    };
    for (FollowedImpostor& followed : _impostorPlaybacks) {
        advance(*followed.coarse, clockMyr + followed.offsetMyr);
        const TimeBracket& now = followed.coarse->shown();
        if (now.lower != followed.shown.lower || now.upper != followed.shown.upper ||
            now.blend != followed.shown.blend) {
            _impostors->invalidate(followed.sceneIndex);
            followed.shown = now;
        }
    }
    for (size_t i = 0; i < _nebulae.size(); ++i) {
        // Streaming, a nebula only seen as its impostor (in the frame culled last) keeps no
        // full-resolution slots: it draws the impostor's steps (ImpostorManager.h, Memory).
        const FollowedImpostor* followed = impostorOf(_sceneIndex[i]);
        if (!exact && followed && !_impostors->wantsFull(_sceneIndex[i])) {
            const NebulaPlayback& coarse = *followed->coarse;
            _nebulae[i]->suspend(coarse.shownTextures(0), coarse.shownTextures(1),
                                 float(coarse.shown().blend));
            continue;
        }
        advance(*_nebulae[i], clockMyr + _offsetsMyr[i]);
        if (_multipleScattering[i]) _multipleScattering[i]->follow(_nebulae[i]->shown(), exact);
    }
}

const ScenePlayback::FollowedImpostor* ScenePlayback::impostorOf(size_t sceneIndex) const
{
    for (const FollowedImpostor& followed : _impostorPlaybacks)
        if (followed.sceneIndex == sceneIndex) return &followed;
    return nullptr;
}

}  // namespace nebula
