// Which nebulae attenuate the stars (render/sky/StarField.h): no GL context (moved from
// tests/gl/StarCompositingTest.cpp, whose renders need one).

#include <gtest/gtest.h>

#include <glm/vec3.hpp>
#include <osg/Texture3D>
#include <vector>

#include "render/sky/StarField.h"
#include "scene/NebulaPlacement.h"

namespace nebula::test {
namespace {

// With more nebulae than samplers, the nearest by bounding sphere attenuate the stars.
TEST(StarCompositing, NearestFourNebulaeAreChosen)
{
    std::vector<StarFieldNebula> nebulae;
    osg::ref_ptr<osg::Texture3D> texture = new osg::Texture3D;
    for (double x : {100.0, 10.0, 50.0, 0.0, 30.0, 20.0}) {
        NebulaSettings s;
        s.position = glm::dvec3(x, 0.0, 0.0);
        s.sizePc = 2.0;
        nebulae.push_back({texture, worldFromTexture(s), 1.0, glm::dvec3(1.0)});
    }
    nebulae[4].volume = nullptr;  // no texture: never chosen
    const std::vector<size_t> chosen =
        nearestNebulae(nebulae, glm::dvec3(1.0, 0.0, 0.0), StarField::kMaxNebulae);
    EXPECT_EQ(chosen, (std::vector<size_t>{3, 1, 5, 2}));
}

}  // namespace
}  // namespace nebula::test
