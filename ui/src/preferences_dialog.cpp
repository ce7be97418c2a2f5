#include "rotafold/ui/preferences_dialog.h"

#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QSettings>
#include <QSpinBox>

namespace rotafold::ui {

Preferences Preferences::remembered() {
    const QSettings settings;
    Preferences preferences;
    preferences.autosaveSeconds =
        settings.value("autosave/intervalSeconds", preferences.autosaveSeconds).toInt();
    preferences.framesPerSecond =
        settings.value("playback/framesPerSecond", preferences.framesPerSecond).toInt();
    preferences.askBeforeNewKeyFrame =
        settings.value("editing/askBeforeNewKeyFrame", preferences.askBeforeNewKeyFrame).toBool();
    return preferences;
}

void Preferences::remember() const {
    QSettings settings;
    settings.setValue("autosave/intervalSeconds", autosaveSeconds);
    settings.setValue("playback/framesPerSecond", framesPerSecond);
    settings.setValue("editing/askBeforeNewKeyFrame", askBeforeNewKeyFrame);
}

bool askPreferences(QWidget* parent, Preferences& preferences) {
    QDialog dialog(parent);
    dialog.setObjectName("PreferencesDialog");
    dialog.setWindowTitle(QDialog::tr("Preferences"));
    auto* autosave = new QSpinBox;
    autosave->setRange(0, 3600);
    autosave->setSuffix(QDialog::tr(" s"));
    autosave->setSpecialValueText(QDialog::tr("off"));
    autosave->setValue(preferences.autosaveSeconds);
    auto* rate = new QSpinBox;
    rate->setRange(1, 120);
    rate->setSuffix(QDialog::tr(" fps"));
    rate->setValue(preferences.framesPerSecond);
    auto* ask =
        new QCheckBox(QDialog::tr("Ask before an edit makes an interpolated frame a key frame"));
    ask->setChecked(preferences.askBeforeNewKeyFrame);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    auto* form = new QFormLayout(&dialog);
    form->addRow(QDialog::tr("Autosave every"), autosave);
    form->addRow(QDialog::tr("Playback frame rate"), rate);
    form->addRow(ask);
    form->addRow(buttons);
    if (dialog.exec() != QDialog::Accepted) {
        return false;
    }
    preferences.autosaveSeconds = autosave->value();
    preferences.framesPerSecond = rate->value();
    preferences.askBeforeNewKeyFrame = ask->isChecked();
    return true;
}

}  // namespace rotafold::ui
