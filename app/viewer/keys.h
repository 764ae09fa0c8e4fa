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
    Auto,       // --mode auto: the cheapest drawing within the budget, chosen as the camera moves
    BudgetDown, // auto's budget E one step lower / higher (0 to 255)
    BudgetUp,
    CycleNormals, // file -> averaged -> face
    ToggleTexture,
    ToggleInterpolation, // perspective-correct <-> screen-space
    ToggleWireframe,
    ShininessDown,
    ShininessUp,
    OrbitLeft,  // the camera turned about the target by a fixed step (the keys a script
    OrbitRight, // can press where a person drags)
    OrbitUp,
    OrbitDown,
    ZoomIn, // one scroll click's zoom
    ZoomOut,
    ResetCamera,
    TogglePanes,       // V: flat / Gouraud / Phong side by side, and back
    CycleError,        // E: the panes' heat maps against Phong, against exact, off
    ToggleRenormalize, // U: Phong's interpolated normal renormalised or as it arrives
    CycleLightTerms,   // C: every reflection component, then ambient, diffuse, specular alone
    TessellationDown,  // < and >: a procedural scene's segments halved / doubled
    TessellationUp,
    Screenshot,
    Help,
    Quit,
};

// The action of a GLFW key code (GLFW_KEY_*, layout independent), if it has one.
// L (light) is not an action: it is held, and read with the mouse (see viewer.cpp).
std::optional<Action> actionForGlfwKey(int key);

// Whether holding the key repeats its action (GLFW_REPEAT): the steps (shininess, budget,
// orbit, zoom), not the switches.
bool repeats(Action action);

// `--keys 3,S,Esc`: names as the help text writes them, case-insensitive for letters;
// NAME*N presses NAME N times (`Left*60`: a scripted drag). Throws Error naming the option
// and the name or count it does not take.
std::vector<Action> parseKeyList(const std::string& list);

// The key list for H and `view --help`, one key per line.
std::string keysHelp();

} // namespace shadelab::viewer
