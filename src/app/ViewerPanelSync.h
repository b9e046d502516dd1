#pragma once
// Between the viewer's panel values (app/ViewerPanel.h) and the scene being edited
// (app/ViewerEdits.h): the panel shows the edited scene; what the panel (or a script's `set`)
// changed is applied to it, once, in the scene file's terms.

#include "app/ViewerEdits.h"
#include "app/ViewerPanel.h"
#include "scene/ViewScript.h"

namespace nebula {

// The panel's values from the edited scene, for nebula `values.nebula.index` (kept; -1: none).
void fillPanel(PanelValues& values, const LiveSceneEdits& edits);

// Applies what differs between `before` and `after` (the render settings, the selected
// nebula's optics and stars) to `edits`. Labels and the clock are the caller's. Returns a line
// for the log saying what changed ("" when nothing the scene holds did).
std::string applyPanel(const PanelValues& before, const PanelValues& after, LiveSceneEdits& edits);

// A script's `set` event into the panel's values, as the widget would have set it (the event
// was checked against the schema when the script was read). Throws InputError "LINE: ..." when
// it names what the scene does not have (a star index past the last star, no nebula selected,
// a nebula whose optics are not editable).
void setPanelValue(PanelValues& values, const ViewScriptEvent& event,
                   const std::string& scriptName);

}  // namespace nebula
