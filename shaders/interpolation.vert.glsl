// --interpolation screen: the lecture's "perspective distortion", on purpose. GL interpolates
// varyings perspective-correctly, and GLSL ES has no `noperspective`, so the vertex shader
// sends v * w and w; GL's perspective-correct interpolation of those, divided in the fragment
// shader (interpolation.frag.glsl), is the screen-space linear interpolation of v:
//     sum(b_i v_i w_i / w_i) / sum(b_i w_i / w_i) = sum(b_i v_i)   (b: screen barycentrics)
// Without SCREEN_SPACE_INTERPOLATION both macros vanish and the shaders are the lecture's.
#ifdef SCREEN_SPACE_INTERPOLATION
out float vClipW;
#define SCREEN_SPACE_VARYING(v) v *= gl_Position.w
#define SCREEN_SPACE_END() vClipW = gl_Position.w
#else
#define SCREEN_SPACE_VARYING(v)
#define SCREEN_SPACE_END()
#endif
