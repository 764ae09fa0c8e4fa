// The lecture's Phong lighting model, shared by the three shading modes. phongLightWeighting()
// returns the lecture's lightWeighting, the sum of the three reflection components:
//     uAmbientLightColor + sum over lights of
//         uDiffuseLightColor * max(N.L, 0) + uSpecularLightColor * max(R.V, 0)^shininess
// The caller multiplies it by the texel colour, which makes k_a = k_d = k_s = that colour,
// exactly as the lecture's fragment shader does. It runs in the vertex shader for flat and
// Gouraud shading and in the fragment shader for Phong shading; app/shading/lighting.h is the
// same function in C++.
//
// Where the lecture leaves a case open, shadelab does what the lecture's code does:
//  - the specular term is added even when N.L < 0 (light behind the surface); R.V can still
//    be positive there. SPECULAR_GUARD (`--specular-guard`) drops it there instead;
//  - the normal passed in is used as given: Phong's interpolated vNormalEye is not
//    renormalised, as in the lecture.
// Where the lecture's formula is undefined, shadelab guards it (docs/extremes.md). A guard
// changes nothing where the formula is defined (same operations, same bits):
//  - pow(0.0, 0.0) is undefined in GLSL: no specular where R.V <= 0, for every shininess
//    (pow(0, a) is 0 anyway for a > 0, so only shininess 0 sees the guard);
//  - normalize() of a zero-length, NaN or Inf vector is undefined: usableDirection() says
//    whether it is defined. A light exactly at the point (L = 0) adds nothing; the eye exactly
//    at the point (V = 0) gets no specular; a normal of zero length, NaN or Inf (from the
//    file, or interpolated through zero) leaves the ambient term alone; a zero R (an
//    unnormalised N of length 1/sqrt(2) along L) gets no specular;
// LECTURE_UNGUARDED removes these guards (tests only: it shows what the lecture's code does).
// shadelab's generated #defines: NUM_LIGHTS (>= 1), HAS_SPOT_LIGHTS when a spot light is in
// the scene, SPECULAR_GUARD, LECTURE_UNGUARDED; and the lecture's experiments (view's U and C,
// --renormalize and --light-terms): RENORMALIZE_NORMAL, NO_AMBIENT, NO_DIFFUSE, NO_SPECULAR.

uniform vec3 uAmbientLightColor;
// Eye space. w = 1: a point light at xyz (the lecture's uLightPosition); w = 0: a directional
// light, xyz the direction towards it. One formula serves both: L = xyz - P * w.
uniform vec4 uLightPosition[NUM_LIGHTS];
uniform vec3 uDiffuseLightColor[NUM_LIGHTS];
uniform vec3 uSpecularLightColor[NUM_LIGHTS];
uniform float uShininess; // the lecture's `const float shininess = 32.0`, now a uniform
#ifdef HAS_SPOT_LIGHTS
// KHR_lights_punctual's cone: clamp(dot(spot direction, -L) * scale + offset, 0, 1)^2;
// scale 0 and offset 1 for lights that are not spots.
uniform vec3 uSpotDirection[NUM_LIGHTS];
uniform vec2 uSpotScaleOffset[NUM_LIGHTS];
#endif

// normalize(v) is defined: v has a non-zero, finite length (false for NaN too).
bool usableDirection(vec3 v) {
#ifdef LECTURE_UNGUARDED
    return true;
#else
    float lengthSquared = dot(v, v);
    return lengthSquared > 0.0 && !isinf(lengthSquared);
#endif
}

// Phong's interpolated normal as the lighting takes it: as it arrives (the lecture's code), or
// made unit length where that is defined (RENORMALIZE_NORMAL: the lecture's "why normalise?").
vec3 fragmentNormal(vec3 normalEye) {
#ifdef RENORMALIZE_NORMAL
    if (usableDirection(normalEye)) return normalize(normalEye);
#endif
    return normalEye;
}

vec3 phongLightWeighting(vec3 positionEye3, vec3 normalEye) {
#ifdef NO_AMBIENT
    vec3 weighting = vec3(0.0); // the lecture's experiment: the ambient term left out
#else
    vec3 weighting = uAmbientLightColor;
#endif
    if (!usableDirection(normalEye)) return weighting; // no normal: ambient only
    bool eyeAtPoint = !usableDirection(positionEye3);
    // Calculate viewVector (V) in eye coordinates as (0.0, 0.0, 0.0) - positionEye3
    vec3 viewVectorEye = eyeAtPoint ? vec3(0.0) : -normalize(positionEye3);
    for (int i = 0; i < NUM_LIGHTS; ++i) {
        vec3 toLight = uLightPosition[i].xyz - positionEye3 * uLightPosition[i].w;
        if (!usableDirection(toLight)) continue; // the light is at the point
        // Calculate the vector (L) to the light source
        vec3 vectorToLightSource = normalize(toLight);
        // Calculate N dot L for diffuse lighting
        float diffuseLightWeighting = max(dot(normalEye, vectorToLightSource), 0.0);
        // Calculate the reflection vector (R) that is needed for specular light. R is zero
        // where an unnormalised N has length 1/sqrt(2) along L (Phong between opposite normals).
        vec3 reflected = reflect(-vectorToLightSource, normalEye);
        float rdotv = 0.0;
        if (usableDirection(reflected)) {
            vec3 reflectionVector = normalize(reflected);
            rdotv = max(dot(reflectionVector, viewVectorEye), 0.0);
        }
#ifdef LECTURE_UNGUARDED
        float specularLightWeighting = pow(rdotv, uShininess);
#else
        float specularLightWeighting = rdotv > 0.0 ? pow(rdotv, uShininess) : 0.0;
#endif
#ifdef SPECULAR_GUARD
        if (!(diffuseLightWeighting > 0.0)) specularLightWeighting = 0.0; // light behind
#endif
#ifdef NO_SPECULAR
        specularLightWeighting = 0.0;
#endif
#ifdef NO_DIFFUSE
        diffuseLightWeighting = 0.0;
#endif
        vec3 lightI = uDiffuseLightColor[i] * diffuseLightWeighting +
                      uSpecularLightColor[i] * specularLightWeighting;
#ifdef HAS_SPOT_LIGHTS
        float cone = clamp(dot(uSpotDirection[i], -vectorToLightSource) *
                               uSpotScaleOffset[i].x + uSpotScaleOffset[i].y, 0.0, 1.0);
        lightI *= cone * cone;
#endif
        weighting += lightI;
    }
    return weighting;
}
