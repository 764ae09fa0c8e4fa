// The matrices every renderer shares: uNMatrix, the framing camera, lights in eye space.
#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/procedural.h"
#include "shading/frame.h"
#include "shading/lighting.h"

namespace shadelab {
namespace {

Scene sphereScene() {
    Scene scene;
    scene.meshes.push_back(procedural::uvSphere(16, 8));
    scene.instances.push_back({0, dmat4(1.0)});
    return scene;
}

TEST(Matrices, NormalMatrixIsTheInverseTransposeOfTheModelView) {
    dmat4 m = glm::translate(dmat4(1.0), dvec3(3, -2, 7));
    m = glm::rotate(m, 0.7, glm::normalize(dvec3(1, 2, 3)));
    m = glm::scale(m, dvec3(2.0, 0.5, 5.0));
    const dmat3 n = normalMatrix(m);
    const dmat3 expected = glm::transpose(glm::inverse(dmat3(m)));
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            EXPECT_NEAR(n[c][r], expected[c][r], 1e-12);
    // What it is for: a normal stays perpendicular to the surface under non-uniform scale.
    const dvec3 tangent = glm::normalize(dvec3(1, -1, 0)), normal = glm::normalize(dvec3(1, 1, 0));
    EXPECT_NEAR(glm::dot(dmat3(m) * tangent, n * normal), 0.0, 1e-12);
    // ...which the model-view matrix itself would not keep.
    EXPECT_GT(std::abs(glm::dot(dmat3(m) * tangent, dmat3(m) * normal)), 0.1);
}

TEST(Matrices, MirroringInstancesFlipTheWinding) {
    Frame frame;
    EXPECT_FALSE(instanceMatrices(frame, {0, glm::scale(dmat4(1.0), dvec3(1, 2, 3))}).mirrored);
    EXPECT_TRUE(instanceMatrices(frame, {0, glm::scale(dmat4(1.0), dvec3(-1, 1, 1))}).mirrored);
}

TEST(Frame, TheDefaultCameraFramesTheWholeScene) {
    const Scene scene = sphereScene();
    RenderSettings settings;
    settings.width = 400;
    settings.height = 300;
    const Frame frame = resolveFrame(scene, settings);
    // Every vertex projects inside the image and inside the depth range.
    for (const vec3& p : scene.meshes[0].positions) {
        const dvec4 clip = frame.clipFromEye * frame.eyeFromWorld * dvec4(dvec3(p), 1.0);
        const dvec3 ndc = dvec3(clip) / clip.w;
        EXPECT_LT(std::abs(ndc.x), 1.0);
        EXPECT_LT(std::abs(ndc.y), 1.0);
        EXPECT_GT(ndc.z, -1.0);
        EXPECT_LT(ndc.z, 1.0);
    }
    // The centre of the scene is on the optical axis.
    const dvec3 centerEye = dvec3(frame.eyeFromWorld * dvec4(0, 0, 0, 1));
    EXPECT_NEAR(centerEye.x, 0.0, 1e-12);
    EXPECT_NEAR(centerEye.y, 0.0, 1e-12);
    EXPECT_LT(centerEye.z, -1.0);
}

TEST(Frame, LookAtFollowsEyeTargetAndUp) {
    RenderSettings settings;
    settings.eye = dvec3(0, 0, 10);
    settings.target = dvec3(0, 0, 0);
    const Frame frame = resolveFrame(sphereScene(), settings);
    const dvec3 origin = dvec3(frame.eyeFromWorld * dvec4(0, 0, 0, 1));
    EXPECT_NEAR(origin.z, -10.0, 1e-12);
    EXPECT_NEAR(frame.znear, 9.0 * 0.9, 1e-6); // hugs the unit sphere (float vertices)
    EXPECT_NEAR(frame.zfar, 11.0 * 1.1, 1e-6);
}

TEST(Frame, OneUserLightReplacesTheScenesLights) {
    Scene scene = sphereScene();
    Light sun;
    sun.type = LightType::Directional;
    sun.directionWorld = dvec3(0, -1, 0); // shining down
    sun.color = vec3(1, 0.5f, 0.25f);
    sun.intensity = 2.0f;
    scene.lights.push_back(sun);
    RenderSettings settings;
    settings.eye = dvec3(0, 0, 10);
    Frame frame = resolveFrame(scene, settings);
    ASSERT_EQ(frame.lights.size(), 1u);
    EXPECT_EQ(frame.lights[0].position, vec4(0, 1, 0, 0)); // towards the sun, eye space
    EXPECT_EQ(frame.lights[0].diffuse, vec3(2, 1, 0.5f));
    settings.lightPositionEye = vec3(1, 2, 3);
    frame = resolveFrame(scene, settings);
    ASSERT_EQ(frame.lights.size(), 1u);
    EXPECT_EQ(frame.lights[0].position, vec4(1, 2, 3, 1));
    EXPECT_EQ(frame.lights[0].diffuse, kDefaultDiffuse);
}

TEST(Frame, RejectsACameraTheSceneDoesNotHave) {
    RenderSettings settings;
    settings.camera = 0;
    try {
        resolveFrame(sphereScene(), settings);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--camera 0: the scene has 0 camera(s)");
    }
}

// The C++ lighting model against values worked out by hand.
TEST(Lighting, MatchesTheLectureEquationAtHandComputedPoints) {
    Frame frame;
    frame.ambient = vec3(0.1f);
    frame.shininess = 2.0f;
    LightEye light;
    light.position = vec4(0, 0, 0, 1); // at the eye
    light.diffuse = vec3(0.5f);
    light.specular = vec3(0.25f);
    frame.lights = {light};
    // Facing the eye at (0,0,-2): N.L = 1, R = V, so 0.1 + 0.5 + 0.25.
    dvec3 w = phongLightWeighting(dvec3(0, 0, -2), dvec3(0, 0, 1), frame);
    EXPECT_NEAR(w.x, 0.85, 1e-7);
    // Tilted 60 degrees: N.L = 0.5, R.V = cos(120 deg) < 0 -> 0.1 + 0.25 + 0.
    const double s = std::sqrt(3.0) / 2.0;
    w = phongLightWeighting(dvec3(0, 0, -2), dvec3(s, 0, 0.5), frame);
    EXPECT_NEAR(w.x, 0.1 + 0.5 * 0.5 + 0.25 * 0.0, 1e-7);
    // Tilted 30 degrees: N.L = s, R.V = cos 60 = 0.5 -> 0.1 + 0.5 s + 0.25 * 0.5^2.
    w = phongLightWeighting(dvec3(0, 0, -2), dvec3(0.5, 0, s), frame);
    EXPECT_NEAR(w.x, 0.1 + 0.5 * s + 0.25 * 0.25, 1e-7);
}

} // namespace
} // namespace shadelab
