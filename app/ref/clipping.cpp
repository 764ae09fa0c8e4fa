#include "ref/clipping.h"

namespace shadelab::ref {
namespace {

// Signed distance to plane `plane` (0..5: near, far, -x, +x, -y, +y); inside where >= 0.
template <typename T> T planeDistance(const glm::vec<4, T>& p, int plane, T guardBand) {
    switch (plane) {
    case 0:
        return p.w + p.z;
    case 1:
        return p.w - p.z;
    case 2:
        return guardBand * p.w + p.x;
    case 3:
        return guardBand * p.w - p.x;
    case 4:
        return guardBand * p.w + p.y;
    default:
        return guardBand * p.w - p.y;
    }
}

template <typename T>
ClipVertex<T> lerpVertex(const ClipVertex<T>& from, const ClipVertex<T>& to, T t,
                         int varyingCount) {
    ClipVertex<T> out;
    out.positionClip = from.positionClip + (to.positionClip - from.positionClip) * t;
    for (int k = 0; k < varyingCount; ++k)
        out.varyings[k] = from.varyings[k] + (to.varyings[k] - from.varyings[k]) * t;
    return out;
}

} // namespace

template <typename T>
bool insideClipVolume(const ClipVertex<T>& a, const ClipVertex<T>& b, const ClipVertex<T>& c,
                      T guardBand) {
    for (int plane = 0; plane < 6; ++plane)
        if (planeDistance(a.positionClip, plane, guardBand) < T(0) ||
            planeDistance(b.positionClip, plane, guardBand) < T(0) ||
            planeDistance(c.positionClip, plane, guardBand) < T(0))
            return false;
    return true;
}

template <typename T>
ClippedPolygon<T> clipTriangle(const ClipVertex<T>& a, const ClipVertex<T>& b,
                               const ClipVertex<T>& c, int varyingCount, T guardBand) {
    ClippedPolygon<T> polygon;
    polygon.count = 3;
    polygon.vertices[0] = a;
    polygon.vertices[1] = b;
    polygon.vertices[2] = c;
    for (int plane = 0; plane < 6 && polygon.count > 0; ++plane) {
        ClippedPolygon<T> next;
        for (int i = 0; i < polygon.count; ++i) {
            const ClipVertex<T>& from = polygon.vertices[i];
            const ClipVertex<T>& to = polygon.vertices[(i + 1) % polygon.count];
            const T dFrom = planeDistance(from.positionClip, plane, guardBand);
            const T dTo = planeDistance(to.positionClip, plane, guardBand);
            if (dFrom >= T(0)) next.vertices[next.count++] = from;
            // The edge crosses the plane: a new vertex where the distance is 0. The parameter
            // is computed from the inside end, so a shared edge clips to the same point from
            // both of its triangles.
            if ((dFrom >= T(0)) != (dTo >= T(0))) {
                next.vertices[next.count++] =
                    dFrom >= T(0) ? lerpVertex(from, to, dFrom / (dFrom - dTo), varyingCount)
                                  : lerpVertex(to, from, dTo / (dTo - dFrom), varyingCount);
            }
        }
        polygon = next;
    }
    return polygon;
}

template bool insideClipVolume<double>(const ClipVertex<double>&, const ClipVertex<double>&,
                                       const ClipVertex<double>&, double);
template bool insideClipVolume<float>(const ClipVertex<float>&, const ClipVertex<float>&,
                                      const ClipVertex<float>&, float);
template ClippedPolygon<double> clipTriangle<double>(const ClipVertex<double>&,
                                                     const ClipVertex<double>&,
                                                     const ClipVertex<double>&, int, double);
template ClippedPolygon<float> clipTriangle<float>(const ClipVertex<float>&,
                                                   const ClipVertex<float>&,
                                                   const ClipVertex<float>&, int, float);

} // namespace shadelab::ref
