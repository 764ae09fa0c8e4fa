// The fragment half of --interpolation screen (see interpolation.vert.glsl): INTERPOLATED(v)
// undoes the vertex shader's v * w, giving v interpolated linearly in screen space.
#ifdef SCREEN_SPACE_INTERPOLATION
in float vClipW;
#define INTERPOLATED(v) ((v) / vClipW)
#else
#define INTERPOLATED(v) (v)
#endif
