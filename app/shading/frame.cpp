#include "shading/frame.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace shadelab {

const char* toString(ShadingMode mode) {
    switch (mode) {
    case ShadingMode::Flat:
        return "flat";
    case ShadingMode::Gouraud:
        return "gouraud";
    case ShadingMode::Phong:
        return "phong";
    }
    return "?";
}

const char* toString(Precision precision) {
    return precision == Precision::Mediump ? "mediump" : "highp";
}

const char* toString(Interpolation interpolation) {
    return interpolation == Interpolation::Screen ? "screen" : "perspective";
}

const char* toString(NormalSource source) {
    switch (source) {
    case NormalSource::File:
        return "file";
    case NormalSource::Averaged:
        return "averaged";
    case NormalSource::Face:
        return "face";
    }
    return "?";
}

namespace {

// The default view direction when the camera frames the scene: from the front (+Z, glTF's
// front), a little from the right and above, so a cube shows three faces and a torus its hole.
const dvec3 kFramingDirection = glm::normalize(dvec3(0.35, 0.45, 1.0));

void resolveCamera(const Scene& scene, const RenderSettings& settings, Frame& frame) {
    const double aspect = static_cast<double>(settings.width) / settings.height;
    BoundingSphere bounds = boundingSphere(scene);
    if (bounds.radius <= 0.0) bounds.radius = 1.0;

    if (settings.camera) {
        const int index = *settings.camera;
        if (index < 0 || index >= static_cast<int>(scene.cameras.size()))
            throw Error("--camera {}: the scene has {} camera(s)", index, scene.cameras.size());
        const Camera& camera = scene.cameras[index];
        // The camera node's transform may carry scale; the view matrix is its rigid inverse.
        dmat4 worldFromCamera = camera.worldFromCamera;
        for (int c = 0; c < 3; ++c)
            worldFromCamera[c] = dvec4(glm::normalize(dvec3(worldFromCamera[c])), 0.0);
        frame.eyeFromWorld = glm::inverse(worldFromCamera);
        frame.znear = settings.znear.value_or(camera.znear);
        if (camera.perspective) {
            // glTF's aspectRatio is ignored: the image's own aspect ratio keeps pixels square.
            const double fov = camera.yfovRadians;
            if (settings.zfar || camera.zfar) {
                frame.zfar = settings.zfar.value_or(camera.zfar.value_or(0.0));
                frame.clipFromEye = glm::perspective(fov, aspect, frame.znear, frame.zfar);
            } else {
                frame.zfar = INFINITY;
                frame.clipFromEye = glm::infinitePerspective(fov, aspect, frame.znear);
            }
        } else {
            frame.zfar = settings.zfar.value_or(camera.zfar.value_or(100.0));
            const double ymag = camera.ymag, xmag = ymag * aspect;
            frame.clipFromEye = glm::ortho(-xmag, xmag, -ymag, ymag, frame.znear, frame.zfar);
        }
        return;
    }

    const double fovY = glm::radians(settings.fovYDegrees);
    const dvec3 target = settings.target.value_or(bounds.center);
    dvec3 eye;
    if (settings.eye) {
        eye = *settings.eye;
    } else {
        // Far enough that the bounding sphere fits both the vertical and horizontal field.
        const double fovX = 2.0 * std::atan(std::tan(fovY / 2.0) * aspect);
        // A 10% margin keeps the silhouette off the image border.
        const double distance = 1.1 * bounds.radius / std::sin(std::min(fovY, fovX) / 2.0);
        eye =
            target + glm::normalize(settings.viewDirection.value_or(kFramingDirection)) * distance;
    }
    if (glm::length(eye - target) == 0.0) throw Error("--eye and --target are the same point");
    if (glm::length(glm::cross(glm::normalize(target - eye), glm::normalize(settings.up))) < 1e-9)
        throw Error("--up is parallel to the view direction");
    frame.eyeFromWorld = glm::lookAt(eye, target, settings.up);

    // Near and far hug the bounding sphere so depth precision is spent on the scene.
    const double centerDistance = glm::length(bounds.center - eye);
    frame.znear = settings.znear.value_or(
        std::max((centerDistance - bounds.radius) * 0.9, bounds.radius * 1e-3));
    frame.zfar = settings.zfar.value_or((centerDistance + bounds.radius) * 1.1);
    if (!(frame.znear > 0.0)) throw Error("--near must be greater than 0");
    if (!(frame.zfar > frame.znear)) throw Error("--far must be greater than --near");
    frame.clipFromEye = glm::perspective(fovY, aspect, frame.znear, frame.zfar);
}

void resolveLights(const Scene& scene, const RenderSettings& settings, Frame& frame) {
    frame.ambient = settings.ambient;
    const bool userLight = settings.lightPositionEye || settings.diffuse || settings.specular;
    if (userLight || scene.lights.empty()) {
        LightEye light;
        if (settings.lightPositionEye) {
            light.position = vec4(*settings.lightPositionEye, 1.0f);
        } else {
            // Up and to the left of the camera, at a distance that scales with the scene,
            // so the highlight sits off-centre where coarse Gouraud shading misses it.
            const BoundingSphere bounds = boundingSphere(scene);
            const dvec3 centerEye = dvec3(frame.eyeFromWorld * dvec4(bounds.center, 1.0));
            const double distance = std::max(glm::length(centerEye), 1e-6);
            light.position = vec4(vec3(dvec3(-0.6, 0.6, 0.0) * distance), 1.0f);
        }
        light.diffuse = settings.diffuse.value_or(kDefaultDiffuse);
        light.specular = settings.specular.value_or(kDefaultSpecular);
        frame.lights.push_back(light);
        return;
    }
    const dmat3 eyeFromWorld3(frame.eyeFromWorld);
    for (const Light& in : scene.lights) {
        LightEye light;
        // KHR intensity scales the colour; the lecture's model has no distance falloff, so
        // none is applied (see docs/DESIGN.md).
        light.diffuse = light.specular = in.color * in.intensity;
        if (in.type == LightType::Directional) {
            light.position = vec4(vec3(glm::normalize(eyeFromWorld3 * -in.directionWorld)), 0.0f);
        } else {
            light.position = vec4(vec3(frame.eyeFromWorld * dvec4(in.positionWorld, 1.0)), 1.0f);
        }
        if (in.type == LightType::Spot) {
            light.spot = true;
            light.spotDirection = vec3(glm::normalize(eyeFromWorld3 * in.directionWorld));
            const double cosOuter = std::cos(in.outerConeRadians);
            const double cosInner = std::cos(in.innerConeRadians);
            const double scale = 1.0 / std::max(0.001, cosInner - cosOuter);
            light.spotScale = static_cast<float>(scale);
            light.spotOffset = static_cast<float>(-cosOuter * scale);
        }
        frame.lights.push_back(light);
    }
}

} // namespace

Frame resolveFrame(const Scene& scene, const RenderSettings& settings) {
    if (settings.width <= 0 || settings.height <= 0) throw Error("--size must be positive");
    Frame frame;
    frame.width = settings.width;
    frame.height = settings.height;
    frame.mode = settings.mode;
    frame.normals = settings.normals;
    frame.precision = settings.precision;
    frame.interpolation = settings.interpolation;
    frame.shininess = settings.shininess;
    frame.background = settings.background;
    frame.specularGuard = settings.specularGuard;
    frame.renormalizeNormal = settings.renormalizeNormal;
    frame.ambientTerm = settings.ambientTerm;
    frame.diffuseTerm = settings.diffuseTerm;
    frame.specularTerm = settings.specularTerm;
    frame.floatDepth = settings.floatDepth;
    resolveCamera(scene, settings, frame);
    resolveLights(scene, settings, frame);
    if (settings.lights > 1) lightsInARing(frame, scene, settings.lights);
    return frame;
}

void lightsInARing(Frame& frame, const Scene& scene, int count) {
    if (count <= 1 || frame.lights.size() != 1) return;
    const LightEye first = frame.lights.front();
    const BoundingSphere bounds = boundingSphere(scene);
    const dvec3 centerEye = dvec3(frame.eyeFromWorld * dvec4(bounds.center, 1.0));
    const dvec3 offset =
        dvec3(first.position) - (first.position.w != 0.0f ? centerEye : dvec3(0.0));
    frame.lights.clear();
    for (int i = 0; i < count; ++i) {
        const double angle = 2.0 * glm::pi<double>() * i / count;
        const double c = std::cos(angle), s = std::sin(angle);
        // About the eye's z axis, the view direction: x and y turn, the depth stays.
        const dvec3 turned(c * offset.x - s * offset.y, s * offset.x + c * offset.y, offset.z);
        LightEye light = first;
        light.position = first.position.w != 0.0f ? vec4(vec3(centerEye + turned), 1.0f)
                                                  : vec4(vec3(turned), 0.0f);
        light.diffuse = first.diffuse / static_cast<float>(count);
        frame.lights.push_back(light);
    }
}

InstanceMatrices instanceMatrices(const Frame& frame, const Instance& instance) {
    InstanceMatrices m;
    m.eyeFromModel = frame.eyeFromWorld * instance.worldFromModel;
    m.normalEyeFromModel = normalMatrix(m.eyeFromModel);
    m.mirrored = glm::determinant(dmat3(m.eyeFromModel)) < 0.0;
    return m;
}

} // namespace shadelab
