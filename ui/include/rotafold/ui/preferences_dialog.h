#pragma once
// Edit ▸ Preferences…: the user's settings that are not part of a project (QSettings).

class QWidget;

namespace rotafold::ui {

struct Preferences {
    int autosaveSeconds = 60;  // 0: no autosave
    int framesPerSecond = 24;  // playback
    bool askBeforeNewKeyFrame = false;

    // As saved (the defaults above where nothing is).
    static Preferences remembered();
    void remember() const;
};

// Shows the preferences; true (and `preferences` changed) on OK.
bool askPreferences(QWidget* parent, Preferences& preferences);

}  // namespace rotafold::ui
