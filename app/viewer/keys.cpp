#include "viewer/keys.h"

#include <algorithm>
#include <cctype>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "core/error.h"

namespace shadelab::viewer {
namespace {

struct KeyBinding {
    int glfwKey;
    const char* name; // as --keys and the help text write it
    Action action;
};

constexpr KeyBinding kBindings[] = {
    {GLFW_KEY_1, "1", Action::Flat},
    {GLFW_KEY_F, "F", Action::Flat},
    {GLFW_KEY_2, "2", Action::Gouraud},
    {GLFW_KEY_G, "G", Action::Gouraud},
    {GLFW_KEY_3, "3", Action::Phong},
    {GLFW_KEY_P, "P", Action::Phong},
    {GLFW_KEY_N, "N", Action::CycleNormals},
    {GLFW_KEY_T, "T", Action::ToggleTexture},
    {GLFW_KEY_I, "I", Action::ToggleInterpolation},
    {GLFW_KEY_W, "W", Action::ToggleWireframe},
    {GLFW_KEY_LEFT_BRACKET, "[", Action::ShininessDown},
    {GLFW_KEY_RIGHT_BRACKET, "]", Action::ShininessUp},
    {GLFW_KEY_R, "R", Action::ResetCamera},
    {GLFW_KEY_S, "S", Action::Screenshot},
    {GLFW_KEY_H, "H", Action::Help},
    {GLFW_KEY_ESCAPE, "Esc", Action::Quit},
    {GLFW_KEY_Q, "Q", Action::Quit},
};

std::string upper(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return text;
}

} // namespace

std::optional<Action> actionForGlfwKey(int key) {
    for (const KeyBinding& binding : kBindings)
        if (binding.glfwKey == key) return binding.action;
    return std::nullopt;
}

std::vector<Action> parseKeyList(const std::string& list) {
    std::vector<Action> actions;
    std::size_t start = 0;
    while (start <= list.size()) {
        std::size_t comma = list.find(',', start);
        if (comma == std::string::npos) comma = list.size();
        const std::string name = list.substr(start, comma - start);
        const auto binding =
            std::find_if(std::begin(kBindings), std::end(kBindings),
                         [&](const KeyBinding& b) { return upper(b.name) == upper(name); });
        if (binding == std::end(kBindings))
            throw Error("--keys '{}': no key '{}' (keys: 1 2 3 F G P N T I W [ ] R S H Esc Q; "
                        "L needs the mouse)",
                        list, name);
        actions.push_back(binding->action);
        start = comma + 1;
    }
    return actions;
}

std::string keysHelp() {
    return "Keys:\n"
           "  1 / F     flat shading\n"
           "  2 / G     Gouraud shading\n"
           "  3 / P     Phong shading\n"
           "  N         normals: file -> averaged -> face (Gouraud and Phong)\n"
           "  T         texture on / off\n"
           "  I         interpolation: perspective-correct <-> screen-space\n"
           "  W         wireframe overlay on / off\n"
           "  [ / ]     shininess halved / doubled\n"
           "  L + mouse hold L and move the mouse to move the light\n"
           "  drag      orbit the camera around the scene's centre\n"
           "  scroll    zoom\n"
           "  R         reset the camera (and the light)\n"
           "  S         screenshot of the framebuffer to a PNG (its path is printed)\n"
           "  H         print these keys\n"
           "  Esc / Q   quit\n";
}

} // namespace shadelab::viewer
