#pragma once
// The viewer's keys: what each one does, the help text that lists them, and the names
// `view --keys` accepts. Real key events (GLFW's) and scripted ones map to the same actions,
// so a scripted run exercises the code a person's key press does.
#include <optional>
#include <string>
#include <vector>

namespace shadelab::viewer {

enum class Action {
    Flat,
    Gouraud,
    Phong,
    CycleNormals,        // file -> averaged -> face
    ToggleTexture,
    ToggleInterpolation, // perspective-correct <-> screen-space
    ToggleWireframe,
    ShininessDown,
    ShininessUp,
    ResetCamera,
    Screenshot,
    Help,
    Quit,
};

// The action of a GLFW key code (GLFW_KEY_*, layout independent), if it has one.
// L (light) is not an action: it is held, and read with the mouse (see viewer.cpp).
std::optional<Action> actionForGlfwKey(int key);

// `--keys 3,S,Esc`: names as the help text writes them, case-insensitive for letters.
// Throws Error naming the option and the name it does not know.
std::vector<Action> parseKeyList(const std::string& list);

// The key list for H and `view --help`, one key per line.
std::string keysHelp();

} // namespace shadelab::viewer
