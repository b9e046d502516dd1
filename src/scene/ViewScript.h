#pragma once
// `nebula view --script FILE` (issue 18): timed input for reproducible runs (tests, benchmarks,
// demos). One event per line, at a time in seconds after the window's first frame; '#' starts
// a comment. Keys and the mouse go through the same event handling as the X server's events;
// `set` changes a panel value exactly as the panel's widgets do.
//
//   0.0   select lit                      the nebula the panel edits (by name or catalogue id)
//   0.5   keydown w                       held until keyup (names: a-z, 0-9, the punctuation
//   1.5   keyup w                           keys, space, escape, return, tab, backspace, f11,
//   1.6   key p                             up, down, left, right, page_up, page_down)
//   2.0   click 240 192                   window pixels from the top left
//   2.5   drag 100 100 140 100            left button from the first point to the second
//   3.0   set render.exposure 1.5         a scene key the panel edits, checked as the scene
//   3.0   set nebula.dust.albedo 0.45       file's would be (nebula.* is the selected nebula's;
//   3.0   set nebula.star[1].offset_pc -3 1 1   nebula.star[J] its J-th [[nebula.star]], from 0)
//   3.2   goto M42                        fly there (as G NAME Return)
//   3.5   wait                            until the background sweeps are in (then the clock
//                                           of the script resumes)
//   4.0   screenshot                      as P
//   4.0   save                            save the scene (as Ctrl+S)
//   5.0   quit
//
// Times must not decrease. The file is checked whole before the window opens: every problem is
// "FILE:LINE: what was expected".

#include <string>
#include <vector>

namespace nebula {

enum class ViewScriptAction {
    Key,
    KeyDown,
    KeyUp,
    Click,
    Drag,
    Set,
    Select,
    GoTo,
    Wait,
    Screenshot,
    Save,
    Quit
};

struct ViewScriptEvent {
    double timeSeconds = 0.0;
    int line = 0;
    ViewScriptAction action = ViewScriptAction::Wait;
    // Key*: the key's name; Set: the key path without a star index ("nebula.star.temperature_k");
    // Select, GoTo: the name.
    std::string name;
    int starIndex = -1;           // Set of nebula.star[J].*
    std::vector<double> numbers;  // Click: x y; Drag: x0 y0 x1 y1; Set: the value (3 for a vector)
    std::string text;             // Set of a text value (render.tone_map), "true"/"false" of labels
};

// The keys `set` accepts, as "section.key" ("nebula.star.luminosity_lsun"), plus "labels".
const std::vector<std::string>& viewScriptSetKeys();

// Throws InputError "NAME:LINE: ..." at the first problem.
std::vector<ViewScriptEvent> parseViewScript(const std::string& text, const std::string& name);
// The file checked as every input is (a regular file, at most 1 MiB).
std::vector<ViewScriptEvent> readViewScript(const std::string& path);

}  // namespace nebula
