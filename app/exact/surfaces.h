#pragma once
// Ray against the true surfaces of scene/analytic.h, in double, in the surface's model space.
// Every function reports every crossing of the ray with the surface inside [tMin, tMax], front
// and back alike (culling is the renderer's business), with the outward unit normal and the
// texture coordinates of the procedural mesh's parameterisation at that point
// (scene/procedural.cpp), so a texture lands where it does on the tessellated mesh.
#include <array>

#include "core/math.h"
#include "scene/analytic.h"

namespace shadelab::exact {

// origin + t direction; direction has unit length, so t is a model-space distance.
struct RayModel {
    dvec3 origin{0.0};
    dvec3 direction{0.0, 0.0, -1.0};
};

struct SurfaceHit {
    double t = 0.0;
    dvec3 normalModel{0.0, 1.0, 0.0}; // unit, outward (the side the mesh's normals face)
    dvec2 texcoord{0.0};              // TEXCOORD_0 of the procedural mesh at the hit
};

// The nearest kCapacity hits of a ray, kept sorted by t. A ray crosses a sphere twice, a
// torus four times and the teapot about a dozen times at most, so the capacity is never
// reached on the shapes here; beyond it the farthest hits are the ones dropped.
template <typename Hit> class NearestHits {
public:
    static constexpr int kCapacity = 32;

    void clear() { size_ = 0; }
    int size() const { return size_; }
    bool empty() const { return size_ == 0; }
    const Hit& operator[](int i) const { return hits_[static_cast<std::size_t>(i)]; }

    void insert(const Hit& hit) {
        int at = size_;
        while (at > 0 && hits_[static_cast<std::size_t>(at - 1)].t > hit.t)
            --at;
        if (at == kCapacity) return; // farther than all kept, and full
        const int last = size_ < kCapacity ? size_ : kCapacity - 1;
        for (int i = last; i > at; --i)
            hits_[static_cast<std::size_t>(i)] = hits_[static_cast<std::size_t>(i - 1)];
        hits_[static_cast<std::size_t>(at)] = hit;
        if (size_ < kCapacity) ++size_;
    }

private:
    std::array<Hit, kCapacity> hits_{};
    int size_ = 0;
};
using HitList = NearestHits<SurfaceHit>;

// The real roots in [lo, hi], ascending, of c[0] + c[1] x + ... + c[degree] x^degree
// (1 <= degree <= 4, c[degree] != 0), where the polynomial changes sign or is exactly zero.
// Root isolation by the roots of the derivative (between two of them the polynomial is
// monotonic), then Newton's method safeguarded by bisection inside each bracket: no closed
// form, so no cancellation at grazing incidence. Returns the number of roots written.
int polynomialRoots(const std::array<double, 5>& c, int degree, double lo, double hi,
                    std::array<double, 4>& roots);

// Sphere of `radius` about the origin.
void intersectSphere(const AnalyticSurface& sphere, const RayModel& ray, double tMin, double tMax,
                     HitList& hits);
// Ring torus around Y: majorRadius to the tube's centre circle, tube radius minorRadius.
void intersectTorus(const AnalyticSurface& torus, const RayModel& ray, double tMin, double tMax,
                    HitList& hits);
// The square y = 0, |x|, |z| <= halfExtent; its front faces +Y.
void intersectPlane(const AnalyticSurface& plane, const RayModel& ray, double tMin, double tMax,
                    HitList& hits);

// Slab test: whether the ray is inside the box somewhere in [tMin, tMax]; *entry (if given)
// is where that part begins.
struct Box {
    dvec3 min{1e300}, max{-1e300};
    void add(const dvec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void add(const Box& b) {
        min = glm::min(min, b.min);
        max = glm::max(max, b.max);
    }
};
bool rayHitsBox(const Box& box, const dvec3& origin, const dvec3& inverseDirection, double tMin,
                double tMax, double* entry = nullptr);

} // namespace shadelab::exact
