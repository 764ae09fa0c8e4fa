// shadelab-bare INPUT_DIR WIDTH HEIGHT OUT.png: the least a program can do to make the image
// `shadelab render` makes of the built-in scene, as the yardstick of shadelab's start-up
// (measure_startup.sh). It links only libEGL, libGLESv2 and libpng: a surfaceless EGL ES 3.0
// context as gpu/platform/egl_context.cpp makes it, an RGBA8 + depth framebuffer as
// gpu::Renderer::render makes it, the shaders, buffers, uniforms and state that
// shadelab-bare-inputs wrote into INPUT_DIR (bare_inputs.cpp describes frame.txt), one draw,
// glReadPixels with the rows flipped top first, and a PNG (8-bit RGBA, zlib level 1, no row
// filter) written to a temporary beside OUT.png, flushed to disk and renamed over it.
// Any failure: one line on stderr, exit status 1.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>
#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

[[noreturn]] __attribute__((format(printf, 1, 2))) void fail(const char* format, ...) {
    std::va_list args;
    va_start(args, format);
    std::fputs("shadelab-bare: ", stderr);
    std::vfprintf(stderr, format, args);
    std::fputc('\n', stderr);
    va_end(args);
    std::exit(1);
}

std::string readFile(const std::string& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) fail("%s: %s", path.c_str(), std::strerror(errno));
    std::string bytes;
    char buffer[1 << 16];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0)
        bytes.append(buffer, n);
    const bool bad = std::ferror(file) != 0;
    std::fclose(file);
    if (bad) fail("%s: cannot read it", path.c_str());
    return bytes;
}

long toInteger(const std::string& text, const char* what) {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(text.c_str(), &end, 0);
    if (text.empty() || *end != '\0' || errno != 0)
        fail("%s '%s': not an integer", what, text.c_str());
    return value;
}

// frame.txt, one `NAME TYPE VALUES...` line each (see bare_inputs.cpp).
struct Uniform {
    std::string name, type;
    GLsizei count = 0;
    std::vector<float> values;
};
struct Attribute {
    GLuint location = 0;
    GLint components = 0;
    std::string bytes;
};
struct Inputs {
    std::map<std::string, std::vector<std::string>> state;
    std::vector<std::pair<std::string, GLuint>> locations;
    std::vector<Attribute> attributes;
    std::vector<Uniform> uniforms;
    std::string dir;

    const std::string& value(const std::string& name, std::size_t i) const {
        const auto it = state.find(name);
        if (it == state.end() || it->second.size() <= i)
            fail("%s/frame.txt: no %s value %zu", dir.c_str(), name.c_str(), i);
        return it->second[i];
    }
    GLint integer(const std::string& name, std::size_t i = 0) const {
        return static_cast<GLint>(toInteger(value(name, i), name.c_str()));
    }
    GLfloat real(const std::string& name, std::size_t i = 0) const {
        return std::strtof(value(name, i).c_str(), nullptr);
    }
    std::string file(const std::string& name) const { return readFile(dir + "/" + value(name, 0)); }
};

Inputs readInputs(const std::string& dir) {
    Inputs in;
    in.dir = dir;
    std::istringstream lines(readFile(dir + "/frame.txt"));
    std::string line;
    while (std::getline(lines, line)) {
        std::istringstream words(line.substr(0, line.find('#')));
        std::string name, type, word;
        if (!(words >> name)) continue;
        std::vector<std::string> values;
        words >> type;
        while (words >> word)
            values.push_back(word);
        if (type.empty()) fail("%s/frame.txt: '%s' has no type", dir.c_str(), name.c_str());
        if (type == "location" && values.size() == 1) {
            in.locations.emplace_back(name,
                                      static_cast<GLuint>(toInteger(values[0], name.c_str())));
        } else if (type == "attribute" && values.size() == 3) {
            in.attributes.push_back({static_cast<GLuint>(toInteger(values[0], name.c_str())),
                                     static_cast<GLint>(toInteger(values[1], name.c_str())),
                                     readFile(dir + "/" + values[2])});
        } else if (type == "uniform" && values.size() >= 2) {
            Uniform u{
                name, values[0], static_cast<GLsizei>(toInteger(values[1], name.c_str())), {}};
            for (std::size_t i = 2; i < values.size(); ++i)
                u.values.push_back(std::strtof(values[i].c_str(), nullptr));
            in.uniforms.push_back(std::move(u));
        } else if (type == "location" || type == "attribute" || type == "uniform") {
            fail("%s/frame.txt: '%s %s' has the wrong number of values", dir.c_str(), name.c_str(),
                 type.c_str());
        } else {
            in.state[name] = std::move(values);
        }
    }
    return in;
}

void createContext(EGLDisplay& display, EGLContext& context) {
    const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!extensions || !std::strstr(extensions, "EGL_MESA_platform_surfaceless") ||
        !getPlatformDisplay)
        fail("EGL has no EGL_MESA_platform_surfaceless");
    display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
        fail("cannot open the surfaceless EGL display");
    if (!eglBindAPI(EGL_OPENGL_ES_API)) fail("cannot bind the OpenGL ES API");
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                                 EGL_NONE};
    context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context == EGL_NO_CONTEXT) fail("cannot create an OpenGL ES 3 context without a config");
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
        fail("cannot make the context current");
}

void checkGl(const char* what) {
    if (const GLenum error = glGetError(); error != GL_NO_ERROR)
        fail("%s: GL error 0x%04x", what, error);
}

GLuint compile(GLenum stage, const std::string& text, const char* what) {
    const GLuint shader = glCreateShader(stage);
    const char* source = text.c_str();
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = "";
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        fail("%s does not compile: %s", what, std::strtok(log, "\n") ? log : "no log");
    }
    return shader;
}

void setUniform(GLuint program, const Uniform& u) {
    const GLint location = glGetUniformLocation(program, u.name.c_str());
    const std::map<std::string, std::size_t> sizes = {{"float", 1}, {"vec2", 2}, {"vec3", 3},
                                                      {"vec4", 4},  {"mat3", 9}, {"mat4", 16}};
    const auto size = sizes.find(u.type);
    if (size == sizes.end() || u.count < 1 ||
        u.values.size() != size->second * static_cast<std::size_t>(u.count))
        fail("uniform %s: '%s' with %zu values for a count of %d", u.name.c_str(), u.type.c_str(),
             u.values.size(), u.count);
    const float* v = u.values.data();
    if (u.type == "float") glUniform1fv(location, u.count, v);
    if (u.type == "vec2") glUniform2fv(location, u.count, v);
    if (u.type == "vec3") glUniform3fv(location, u.count, v);
    if (u.type == "vec4") glUniform4fv(location, u.count, v);
    if (u.type == "mat3") glUniformMatrix3fv(location, u.count, GL_FALSE, v);
    if (u.type == "mat4") glUniformMatrix4fv(location, u.count, GL_FALSE, v);
}

void enable(GLenum capability, bool on) { on ? glEnable(capability) : glDisable(capability); }

// Draws into the bound framebuffer as gpu::Renderer::draw does.
void draw(const Inputs& in) {
    glViewport(in.integer("viewport", 0), in.integer("viewport", 1), in.integer("viewport", 2),
               in.integer("viewport", 3));
    glClearColor(in.real("clear_color", 0), in.real("clear_color", 1), in.real("clear_color", 2),
                 in.real("clear_color", 3));
    glClearDepthf(in.real("clear_depth"));
    glDepthMask(in.integer("depth_mask") ? GL_TRUE : GL_FALSE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    enable(GL_DEPTH_TEST, in.integer("depth_test") != 0);
    glDepthFunc(static_cast<GLenum>(in.integer("depth_func")));
    enable(GL_BLEND, in.integer("blend") != 0);

    const GLuint vertex = compile(GL_VERTEX_SHADER, in.file("vertex_shader"), "the vertex shader");
    const GLuint fragment =
        compile(GL_FRAGMENT_SHADER, in.file("fragment_shader"), "the fragment shader");
    const GLuint program = glCreateProgram();
    glAttachShader(program, vertex);
    glAttachShader(program, fragment);
    for (const auto& [name, location] : in.locations)
        glBindAttribLocation(program, location, name.c_str());
    glLinkProgram(program);
    glDeleteShader(vertex);
    glDeleteShader(fragment);
    GLint linked = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &linked);
    if (!linked) fail("the shaders do not link");
    glUseProgram(program);
    for (const Uniform& u : in.uniforms)
        setUniform(program, u);

    enable(GL_CULL_FACE, in.integer("cull_face") != 0);
    glCullFace(static_cast<GLenum>(in.integer("cull_face_mode")));
    glFrontFace(static_cast<GLenum>(in.integer("front_face")));

    GLuint vertexArray = 0;
    glGenVertexArrays(1, &vertexArray);
    glBindVertexArray(vertexArray);
    const auto upload = [](GLenum target, const std::string& bytes) {
        GLuint buffer = 0;
        glGenBuffers(1, &buffer);
        glBindBuffer(target, buffer);
        glBufferData(target, static_cast<GLsizeiptr>(bytes.size()), bytes.data(), GL_STATIC_DRAW);
    };
    for (const Attribute& a : in.attributes) {
        upload(GL_ARRAY_BUFFER, a.bytes);
        glEnableVertexAttribArray(a.location);
        glVertexAttribPointer(a.location, a.components, GL_FLOAT, GL_FALSE, 0, nullptr);
    }
    const bool indexed = in.state.count("index_buffer") != 0;
    if (indexed) upload(GL_ELEMENT_ARRAY_BUFFER, in.file("index_buffer"));
    checkGl("uploading the mesh");
    if (indexed)
        glDrawElements(GL_TRIANGLES, in.integer("draw_count"), GL_UNSIGNED_INT, nullptr);
    else
        glDrawArrays(GL_TRIANGLES, 0, in.integer("draw_count"));
    glBindVertexArray(0);
    checkGl("drawing the mesh");
}

struct PngError {
    std::jmp_buf jump;
    char message[256] = "";
};
void onPngError(png_structp png, png_const_charp message) {
    auto* error = static_cast<PngError*>(png_get_error_ptr(png));
    std::snprintf(error->message, sizeof error->message, "%s", message);
    std::longjmp(error->jump, 1);
}
void onPngWarning(png_structp, png_const_charp) {}

bool encodePng(std::FILE* file, png_uint_32 width, png_uint_32 height, png_bytepp rows,
               PngError& error) {
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, onPngError, onPngWarning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(error.jump)) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_init_io(png, file);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1);
    png_set_filter(png, 0, PNG_FILTER_NONE);
    png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL); // as shadelab's encodePng: the same bytes
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

// A temporary beside the target, written, flushed to disk and renamed over it.
void writePng(const std::string& path, int width, int height, std::vector<unsigned char>& topDown) {
    const std::size_t slash = path.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const std::string temporary = folder + "." + name + "." + std::to_string(getpid()) + ".tmp";
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    for (std::size_t y = 0; y < rows.size(); ++y)
        rows[y] = topDown.data() + y * static_cast<std::size_t>(width) * 4;

    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    if (!file)
        fail("%s: cannot create its temporary %s: %s", path.c_str(), temporary.c_str(),
             std::strerror(errno));
    PngError error;
    const bool encoded = encodePng(file, static_cast<png_uint_32>(width),
                                   static_cast<png_uint_32>(height), rows.data(), error);
    const bool flushed = encoded && std::fflush(file) == 0 && fsync(fileno(file)) == 0;
    const int reason = errno;
    const bool closed = std::fclose(file) == 0;
    if (encoded && flushed && closed && std::rename(temporary.c_str(), path.c_str()) == 0) return;
    const int last = errno;
    std::remove(temporary.c_str());
    if (!encoded)
        fail("%s: libpng: %s", path.c_str(), error.message[0] ? error.message : "out of memory");
    fail("%s: %s", path.c_str(), std::strerror(flushed ? last : reason));
}

int side(const char* text, const char* what) {
    const long value = toInteger(text, what);
    if (value <= 0 || value > 16384) fail("%s %s: expected 1 to 16384", what, text);
    return static_cast<int>(value);
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 5) fail("usage: shadelab-bare INPUT_DIR WIDTH HEIGHT OUT.png");
    const int width = side(argv[2], "WIDTH"), height = side(argv[3], "HEIGHT");
    const Inputs in = readInputs(argv[1]);
    if (in.integer("size", 0) != width || in.integer("size", 1) != height)
        fail("%s was written for %dx%d, not %dx%d", argv[1], in.integer("size", 0),
             in.integer("size", 1), width, height);

    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    createContext(display, context);

    // The off-screen framebuffer of gpu::Renderer::ensureFramebuffer.
    GLint renderbufferLimit = 0, viewportLimit[2] = {0, 0};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbufferLimit);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewportLimit);
    if (width > renderbufferLimit || height > renderbufferLimit || width > viewportLimit[0] ||
        height > viewportLimit[1])
        fail("%dx%d: larger than this driver's limit", width, height);
    GLuint framebuffer = 0, color = 0, depth = 0;
    glGenFramebuffers(1, &framebuffer);
    glGenRenderbuffers(1, &color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, static_cast<GLenum>(in.integer("depth_format")), width,
                          height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    checkGl("creating the off-screen framebuffer");
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        fail("the off-screen framebuffer is incomplete");

    draw(in);

    // gpu::readFramebuffer: GL's row 0 is the bottom, the PNG's the top.
    const std::size_t rowBytes = static_cast<std::size_t>(width) * 4;
    std::vector<unsigned char> bottomUp(rowBytes * static_cast<std::size_t>(height)),
        topDown(bottomUp.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    checkGl("reading back the image");
    for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y)
        std::memcpy(topDown.data() + y * rowBytes,
                    bottomUp.data() + (static_cast<std::size_t>(height) - 1 - y) * rowBytes,
                    rowBytes);
    writePng(argv[4], width, height, topDown);

    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    eglTerminate(display);
    return 0;
}
