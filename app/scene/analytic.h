#pragma once
// The true surface a procedural mesh approximates (scene/procedural.h), kept beside the mesh
// so the exact renderer (app/exact/) can ray-cast the surface itself rather than its
// triangles. Model space, with the conventions of the procedural builders: Y up, the
// sphere/torus centred on the origin, the plane y = 0 facing +Y, the teapot as Newell's
// patches turned Y up. Files loaded from glTF have none.
namespace shadelab {

struct AnalyticSurface {
    enum class Kind { Sphere, Torus, Plane, Teapot };
    Kind kind = Kind::Sphere;
    double radius = 1.0;      // Sphere
    double majorRadius = 1.0; // Torus: the tube's centre circle around Y
    double minorRadius = 0.35;
    double halfExtent = 1.0; // Plane: x and z from -halfExtent to +halfExtent
};

inline const char* toString(AnalyticSurface::Kind kind) {
    switch (kind) {
    case AnalyticSurface::Kind::Sphere:
        return "sphere";
    case AnalyticSurface::Kind::Torus:
        return "torus";
    case AnalyticSurface::Kind::Plane:
        return "plane";
    case AnalyticSurface::Kind::Teapot:
        return "teapot";
    }
    return "?";
}

} // namespace shadelab
