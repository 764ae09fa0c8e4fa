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
    {GLFW_KEY_A, "A", Action::Auto},
    {GLFW_KEY_MINUS, "-", Action::BudgetDown},
    {GLFW_KEY_KP_SUBTRACT, "-", Action::BudgetDown},
    {GLFW_KEY_EQUAL, "+", Action::BudgetUp}, // the key that says + (shifted) and = on US layouts
    {GLFW_KEY_KP_ADD, "+", Action::BudgetUp},
    {GLFW_KEY_N, "N", Action::CycleNormals},
    {GLFW_KEY_T, "T", Action::ToggleTexture},
    {GLFW_KEY_I, "I", Action::ToggleInterpolation},
    {GLFW_KEY_W, "W", Action::ToggleWireframe},
    {GLFW_KEY_LEFT_BRACKET, "[", Action::ShininessDown},
    {GLFW_KEY_RIGHT_BRACKET, "]", Action::ShininessUp},
    {GLFW_KEY_LEFT, "Left", Action::OrbitLeft},
    {GLFW_KEY_RIGHT, "Right", Action::OrbitRight},
    {GLFW_KEY_UP, "Up", Action::OrbitUp},
    {GLFW_KEY_DOWN, "Down", Action::OrbitDown},
    {GLFW_KEY_PAGE_UP, "PgUp", Action::ZoomIn},
    {GLFW_KEY_PAGE_DOWN, "PgDn", Action::ZoomOut},
    {GLFW_KEY_R, "R", Action::ResetCamera},
    {GLFW_KEY_V, "V", Action::TogglePanes},
    {GLFW_KEY_E, "E", Action::CycleError},
    {GLFW_KEY_U, "U", Action::ToggleRenormalize},
    {GLFW_KEY_C, "C", Action::CycleLightTerms},
    {GLFW_KEY_COMMA, "<", Action::TessellationDown}, // the keys that say < and > (shifted)
    {GLFW_KEY_PERIOD, ">", Action::TessellationUp},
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

bool repeats(Action action) {
    switch (action) {
    case Action::ShininessDown:
    case Action::ShininessUp:
    case Action::BudgetDown:
    case Action::BudgetUp:
    case Action::OrbitLeft:
    case Action::OrbitRight:
    case Action::OrbitUp:
    case Action::OrbitDown:
    case Action::ZoomIn:
    case Action::ZoomOut:
        return true;
    default:
        return false;
    }
}

std::vector<Action> parseKeyList(const std::string& list) {
    // A list that long is a mistake (a frame per key), not a script anyone means.
    constexpr long kMostPresses = 1000000;
    std::vector<Action> actions;
    std::size_t start = 0;
    while (start <= list.size()) {
        std::size_t comma = list.find(',', start);
        if (comma == std::string::npos) comma = list.size();
        std::string name = list.substr(start, comma - start);
        long count = 1;
        // "*" is no key's name: NAME*N repeats. ("-*3" is three presses of "-".)
        if (const std::size_t star = name.rfind('*'); star != std::string::npos && star > 0) {
            const std::string digits = name.substr(star + 1);
            if (digits.empty() || digits.size() > 7 ||
                !std::all_of(digits.begin(), digits.end(),
                             [](unsigned char c) { return std::isdigit(c); }) ||
                (count = std::stol(digits)) < 1)
                throw Error("--keys '{}': '{}' must be NAME*N with N from 1 to {}", list, name,
                            kMostPresses);
            name.resize(star);
        }
        const auto binding =
            std::find_if(std::begin(kBindings), std::end(kBindings),
                         [&](const KeyBinding& b) { return upper(b.name) == upper(name); });
        if (binding == std::end(kBindings))
            throw Error(
                "--keys '{}': no key '{}' (keys: 1 2 3 A F G P - + N T I W [ ] Left Right Up Down "
                "PgUp PgDn R V E U C < > S H Esc Q, NAME*N for N presses; L needs the mouse)",
                list, name);
        if (static_cast<long>(actions.size()) + count > kMostPresses)
            throw Error("--keys '{}': more than {} presses", list, kMostPresses);
        actions.insert(actions.end(), static_cast<std::size_t>(count), binding->action);
        start = comma + 1;
    }
    return actions;
}

std::string keysHelp() {
    return "Keys:\n"
           "  1 / F     flat shading\n"
           "  2 / G     Gouraud shading\n"
           "  3 / P     Phong shading\n"
           "  A         auto: per primitive the cheapest drawing within E steps of Phong,\n"
           "            chosen again as the camera, the light or the window changes\n"
           "  - / +     auto's budget E one step lower / higher (start: --max-error)\n"
           "  N         normals: file -> averaged -> face (Gouraud and Phong)\n"
           "  T         texture on / off\n"
           "  I         interpolation: perspective-correct <-> screen-space\n"
           "  W         wireframe overlay on / off\n"
           "  [ / ]     shininess halved / doubled\n"
           "  L+mouse   hold L and move the mouse to move the light\n"
           "  drag      orbit the camera around the scene's centre\n"
           "  arrows    orbit by 5 degrees a press\n"
           "  scroll    zoom (PgUp / PgDn: one click in / out)\n"
           "  R         reset the camera (and the light)\n"
           "  V         panes side by side: flat, Gouraud and Phong (or --panes), one camera,\n"
           "            each labelled with its triangles and drawing time; V again: one mode\n"
           "  E         the panes' error as compare's heat map: against Phong, against the\n"
           "            exact image (--procedural scenes), off\n"
           "  U         Phong's interpolated normal renormalised / as it arrives (the\n"
           "            lecture's \"why normalise?\"; --renormalize)\n"
           "  C         the light's components: all, then ambient, diffuse, specular alone\n"
           "            (--light-terms)\n"
           "  < / >     a --procedural scene's segments halved / doubled\n"
           "  S         screenshot of the framebuffer to a PNG (its path is printed)\n"
           "  H         print these keys\n"
           "  Esc / Q   quit\n";
}

} // namespace shadelab::viewer
