// Which sprite of the scene-star field a nebula's illuminating star is (SceneGraphBuilder's
// sceneStarSpriteIndex): the viewer's panel moves that sprite when the star is edited, so the
// index must follow sceneStarSprites' order exactly: [[star]] entries first, then each
// reflection nebula's visible, non-catalogue stars (a default star included).

#include <gtest/gtest.h>

#include "render/core/SceneGraphBuilder.h"
#include "scene/NebulaOptics.h"
#include "scene/SceneLoader.h"

namespace nebula {
namespace {

const char* kScene = R"(
[camera]
position = [0.0, -30.0, 0.0]
look_at = [0.0, 0.0, 0.0]
[[star]]
position = [5.0, 5.0, 5.0]
abs_mag = 1.0
[[nebula]]
name = "two stars"
size_pc = 10.0
[[nebula.star]]
offset_pc = [1.0, 0.0, 0.0]
[[nebula.star]]
offset_pc = [-1.0, 0.0, 0.0]
visible = false
[[nebula.star]]
offset_pc = [0.0, 2.0, 0.0]
luminosity_lsun = 500.0
[[nebula]]
name = "glow"
optics_model = "emission_absorption"
position = [30.0, 0.0, 0.0]
[[nebula]]
name = "default star"
position = [-30.0, 0.0, 0.0]
size_pc = 6.0
)";

TEST(SceneStarSpriteIndex, FollowsTheOrderOfTheSceneSprites)
{
    const SceneLoadResult loaded = loadSceneString(kScene, "stars.toml");
    ASSERT_TRUE(loaded.ok()) << loaded.errors.front().format();
    const Scene& scene = loaded.scene;
    const std::vector<StarSprite> sprites = sceneStarSprites(scene);
    ASSERT_EQ(sprites.size(), 4u);  // the [[star]], two visible stars, the default star
    EXPECT_EQ(sceneStarSpriteIndex(scene, 0, 0), 1);
    EXPECT_EQ(sceneStarSpriteIndex(scene, 0, 1), -1);  // not visible
    EXPECT_EQ(sceneStarSpriteIndex(scene, 0, 2), 2);
    EXPECT_EQ(sceneStarSpriteIndex(scene, 1, 0), -1);  // no stars: emission-absorption
    EXPECT_EQ(sceneStarSpriteIndex(scene, 2, 0), 3);
    EXPECT_EQ(sceneStarSpriteIndex(scene, 2, 1), -1);  // no such star
    for (const auto& [nebula, star] : {std::pair<size_t, size_t>{0, 0}, {0, 2}, {2, 0}}) {
        const std::optional<StarSprite> sprite = nebulaStarSprite(
            scene.nebulae[nebula], effectiveIlluminatingStars(scene.nebulae[nebula])[star]);
        ASSERT_TRUE(sprite);
        const StarSprite& drawn = sprites[size_t(sceneStarSpriteIndex(scene, nebula, star))];
        EXPECT_EQ(drawn.positionPc, sprite->positionPc);
        EXPECT_EQ(drawn.absMag, sprite->absMag);
        EXPECT_EQ(drawn.colour, sprite->colour);
    }
}

}  // namespace
}  // namespace nebula
