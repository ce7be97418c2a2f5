#pragma once
// The options of the long searches, asked in dialogs and remembered between sessions.

#include "rotafold/motion_generator.h"
#include "rotafold/repair.h"
#include "rotafold/shape_optimizer.h"

class QWidget;

namespace rotafold::ui {

// Motion ▸ Optimise Shape of This Frame…: the last options used (defaults when none or when a
// hand-edited setting is out of range), and asking for them. On OK the options are validated
// (the reason is shown when they cannot be used) and remembered; false when cancelled or unusable.
ShapeOptimizerOptions rememberedShapeOptions();
bool askShapeOptions(QWidget* parent, ShapeOptimizerOptions& options);

// Motion ▸ Generate Motion…: the same for the motion generation; `paperThickness` [mm] is shown
// as the contact tolerance.
MotionGenerationOptions rememberedGenerationOptions();
bool askGenerationOptions(QWidget* parent, double paperThickness, MotionGenerationOptions& options);

// Motion ▸ Make It Fold…: the fold band and what may change (QSettings group "repair"); the
// tolerances and searches are Generate Motion's remembered ones.
RepairOptions rememberedRepairOptions();
bool askRepairOptions(QWidget* parent, RepairOptions& options);

}  // namespace rotafold::ui
