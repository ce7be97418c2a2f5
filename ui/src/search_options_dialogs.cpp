// The options dialogs of the long searches: Motion ▸ Optimise Shape of This Frame… and Motion ▸
// Generate Motion…, Motion ▸ Make It Fold…, and the choices they remember between sessions
// (QSettings groups "shapeOptimisation", "motionGeneration" and "repair").
#include "rotafold/ui/search_options_dialogs.h"

#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <functional>
#include <numbers>

#include "rotafold/error.h"

namespace rotafold::ui {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The shape-search options as QSettings keys of the current group (Optimise Shape of This
// Frame and Generate Motion keep theirs apart).
ShapeOptimizerOptions readShapeOptions(const QSettings& settings, ShapeOptimizerOptions options) {
    options.foldAngleMin =
        settings.value("foldAngleMinDeg", options.foldAngleMin / kDegree).toDouble() * kDegree;
    options.foldAngleMax =
        settings.value("foldAngleMaxDeg", options.foldAngleMax / kDegree).toDouble() * kDegree;
    options.torsionBound = settings.value("torsionBound", options.torsionBound).toDouble();
    options.smoothnessWeight =
        settings.value("smoothnessWeight", options.smoothnessWeight).toDouble();
    options.targetGap = settings.value("targetGap", options.targetGap).toDouble();
    options.maxEvaluations = settings.value("maxEvaluations", options.maxEvaluations).toInt();
    options.avoidCollisions = settings.value("avoidCollisions", options.avoidCollisions).toBool();
    return options;
}

void writeShapeOptions(QSettings& settings, const ShapeOptimizerOptions& options) {
    settings.setValue("foldAngleMinDeg", options.foldAngleMin / kDegree);
    settings.setValue("foldAngleMaxDeg", options.foldAngleMax / kDegree);
    settings.setValue("torsionBound", options.torsionBound);
    settings.setValue("smoothnessWeight", options.smoothnessWeight);
    settings.setValue("targetGap", options.targetGap);
    settings.setValue("maxEvaluations", options.maxEvaluations);
    settings.setValue("avoidCollisions", options.avoidCollisions);
}

QDoubleSpinBox* numberBox(double value, double lo, double hi, int decimals, const QString& suffix) {
    auto* box = new QDoubleSpinBox;
    box->setRange(lo, hi);
    box->setDecimals(decimals);
    box->setSuffix(suffix);
    box->setValue(value);
    return box;
}

// A whole-number field named `name` (the tests find it by that name).
QSpinBox* countBox(const char* name, int value, int lo, int hi, const QString& tip = QString()) {
    auto* box = new QSpinBox;
    box->setObjectName(name);
    box->setRange(lo, hi);
    box->setValue(value);
    box->setToolTip(tip);
    return box;
}

// The rows of a form that edit the shape-search options; read() gives them back.
class ShapeOptionRows {
public:
    ShapeOptionRows(QFormLayout* form, const ShapeOptimizerOptions& options, bool withTarget)
        : m_options(options) {
        m_foldMin = numberBox(options.foldAngleMin / kDegree, -179.0, 179.0, 1, " °");
        m_foldMax = numberBox(options.foldAngleMax / kDegree, -179.0, 179.0, 1, " °");
        m_torsion = numberBox(options.torsionBound, 0.0001, 1.0, 4, " /mm");
        m_smooth = numberBox(options.smoothnessWeight, 0.0, 100.0, 4, QString());
        m_smooth->setToolTip(
            QObject::tr("Weight of the bending of the fold-angle and torsion profiles: larger "
                        "keeps them smoother, smaller lets the gap close further"));
        m_evaluations = countBox("MaxEvaluations", options.maxEvaluations, 10, 100000);
        m_collisions = new QCheckBox(QObject::tr("No collisions between the segments"));
        m_collisions->setChecked(options.avoidCollisions);
        form->addRow(QObject::tr("Fold angle from:"), m_foldMin);
        form->addRow(QObject::tr("Fold angle to:"), m_foldMax);
        form->addRow(QObject::tr("Torsion within ±:"), m_torsion);
        form->addRow(QObject::tr("Smoothness weight:"), m_smooth);
        if (withTarget) {
            m_target = numberBox(options.targetGap, 0.0, 100.0, 3, " mm");
            m_target->setToolTip(QObject::tr(
                "Stop as soon as the mean gap is this small (0: as small as possible)"));
            form->addRow(QObject::tr("Stop at mean gap:"), m_target);
        }
        form->addRow(QObject::tr("At most evaluations:"), m_evaluations);
        form->addRow(QString(), m_collisions);
    }

    ShapeOptimizerOptions read() const {
        ShapeOptimizerOptions chosen = m_options;
        chosen.foldAngleMin = m_foldMin->value() * kDegree;
        chosen.foldAngleMax = m_foldMax->value() * kDegree;
        chosen.torsionBound = m_torsion->value();
        chosen.smoothnessWeight = m_smooth->value();
        if (m_target) {
            chosen.targetGap = m_target->value();
        }
        chosen.maxEvaluations = m_evaluations->value();
        chosen.avoidCollisions = m_collisions->isChecked();
        return chosen;
    }

private:
    ShapeOptimizerOptions m_options;
    QDoubleSpinBox *m_foldMin, *m_foldMax, *m_torsion, *m_smooth, *m_target = nullptr;
    QSpinBox* m_evaluations;
    QCheckBox* m_collisions;
};

// OK (named `okText`) and Cancel at the bottom of `form`, wired to `dialog`.
void addDialogButtons(QDialog& dialog, QFormLayout* form, const QString& okText) {
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->button(QDialogButtonBox::Ok)->setText(okText);
    form->addRow(buttons);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
}

}  // namespace

namespace {

// Runs an options' validate(); on failure shows why and returns false.
bool optionsUsable(QWidget* parent, const std::function<void()>& validate) {
    try {
        validate();
        return true;
    } catch (const Error& error) {
        QMessageBox box(QMessageBox::Warning, QObject::tr("Rotafold"),
                        QObject::tr("These options cannot be used."), QMessageBox::Ok, parent);
        box.setInformativeText(QString::fromStdString(error.what()));
        box.exec();
        return false;
    }
}

}  // namespace

ShapeOptimizerOptions rememberedShapeOptions() {
    QSettings settings;
    settings.beginGroup("shapeOptimisation");
    ShapeOptimizerOptions options = readShapeOptions(settings, ShapeOptimizerOptions{});
    try {
        options.validate();
    } catch (const Error&) {
        options = ShapeOptimizerOptions{};  // a hand-edited setting out of range
    }
    return options;
}

bool askShapeOptions(QWidget* parent, ShapeOptimizerOptions& options) {
    QDialog dialog(parent);
    dialog.setObjectName("ShapeOptimisationDialog");
    dialog.setWindowTitle(QObject::tr("Optimise Shape of This Frame"));
    auto* form = new QFormLayout(&dialog);
    const ShapeOptionRows rows(form, options, true);
    form->addRow(
        new QLabel(QObject::tr("The frame's mean fold angle is held and its rulings must stay "
                               "valid at the export sampling.")));
    addDialogButtons(dialog, form, QObject::tr("Optimise"));
    if (dialog.exec() != QDialog::Accepted) {
        return false;
    }
    const ShapeOptimizerOptions chosen = rows.read();
    if (!optionsUsable(parent, [&chosen] { chosen.validate(); })) {
        return false;
    }
    options = chosen;
    QSettings settings;
    settings.beginGroup("shapeOptimisation");
    writeShapeOptions(settings, chosen);
    return true;
}

MotionGenerationOptions rememberedGenerationOptions() {
    QSettings settings;
    settings.beginGroup("motionGeneration");
    MotionGenerationOptions options;
    options.meanGapTolerance =
        settings.value("meanGapTolerance", options.meanGapTolerance).toDouble();
    options.maxGapTolerance = settings.value("maxGapTolerance", options.maxGapTolerance).toDouble();
    options.maxKeyFrames = settings.value("maxKeyFrames", options.maxKeyFrames).toInt();
    options.gap = settings.value("materialGap", false).toBool() ? GapDefinition::Material
                                                                : GapDefinition::PointToPolyline;
    options.finalGlobalSamples =
        settings.value("finalGlobalSamples", options.finalGlobalSamples).toInt();
    options.finalLocalStarts = settings.value("finalLocalStarts", options.finalLocalStarts).toInt();
    options.finalMeanFoldTolerance =
        settings.value("finalMeanFoldTolerance", options.finalMeanFoldTolerance).toDouble();
    options.maxControlValues = settings.value("maxControlValues", options.maxControlValues).toInt();
    options.finalFoldMayMove =
        settings.value("finalFoldMayMove", options.finalFoldMayMove).toBool();
    options.verifyAtExportSampling =
        settings.value("verifyAtExportSampling", options.verifyAtExportSampling).toBool();
    options.shape = readShapeOptions(settings, options.shape);
    try {
        options.validate();
    } catch (const Error&) {
        options = MotionGenerationOptions{};
    }
    return options;
}

bool askGenerationOptions(QWidget* parent, double paperThickness,
                          MotionGenerationOptions& options) {
    QDialog dialog(parent);
    dialog.setObjectName("MotionGenerationDialog");
    dialog.setWindowTitle(QObject::tr("Generate Motion"));
    auto* form = new QFormLayout(&dialog);
    form->addRow(new QLabel(QObject::tr(
        "From the flat and the final key frame, key frames with optimised shapes are added "
        "where frames miss these tolerances; the motion replaces the key frames in one undo "
        "step.")));
    auto* mean = numberBox(options.meanGapTolerance, 0.001, 100.0, 3, " mm");
    mean->setObjectName("MeanGapTolerance");
    auto* max = numberBox(options.maxGapTolerance, 0.001, 100.0, 3, " mm");
    max->setObjectName("MaxGapTolerance");
    auto* keys = countBox("MaxKeyFrames", options.maxKeyFrames, 2, 64);
    auto* material = new QCheckBox(QObject::tr("Judge the material gap"));
    material->setObjectName("JudgeMaterialGap");
    material->setChecked(options.gap == GapDefinition::Material);
    material->setToolTip(QObject::tr(
        "The tolerances judge, and the key frames close, the distance between the same point "
        "of paper as both segments place it, instead of the paper's metric (a boundary to the "
        "nearest point of its neighbour's)"));
    auto* contact =
        new QLabel(QObject::tr("Faces crossing by less than the paper's thickness, %1 mm (set "
                               "under Motion), touch rather than collide.")
                       .arg(paperThickness));
    contact->setObjectName("GenerationContact");
    auto* exportSampling = new QCheckBox(QObject::tr("Check every frame at the export sampling"));
    exportSampling->setChecked(options.verifyAtExportSampling);
    auto* finalSamples = countBox(
        "FinalGlobalSamples", options.finalGlobalSamples, 0, 10000,
        QObject::tr("Start shapes the final state's search measures before its local searches "
                    "(0: only the design's own)"));
    auto* finalStarts = countBox("FinalLocalStarts", options.finalLocalStarts, 1, 100);
    auto* finalFold = numberBox(options.finalMeanFoldTolerance / kDegree, 0.0, 90.0, 1, " °");
    finalFold->setObjectName("FinalMeanFoldTolerance");
    finalFold->setToolTip(
        QObject::tr("How far the final state's mean fold angle may move from the "
                    "design's to close the seam"));
    auto* mayMove = new QCheckBox(
        QObject::tr("Fold to where the seam closes when it does not close near this fold"));
    mayMove->setObjectName("FinalFoldMayMove");
    mayMove->setChecked(options.finalFoldMayMove);
    mayMove->setToolTip(QObject::tr(
        "A final key frame's fold is a guess: when no shape near it closes the seam, look for "
        "the mean fold at which it closes (without the segments passing through each other) "
        "and fold the final key frame there; otherwise it keeps its fold and the result says "
        "where it would close"));
    auto* controlValues = countBox(
        "MaxControlValues", options.maxControlValues, 0, 41,
        QObject::tr("While the final seam stays open the fold-angle and torsion control values "
                    "are raised two at a time up to this (0: never)"));
    form->addRow(QObject::tr("Mean gap of every frame at most:"), mean);
    form->addRow(QObject::tr("Largest gap at most:"), max);
    form->addRow(QObject::tr("At most key frames:"), keys);
    form->addRow(QString(), material);
    form->addRow(QString(), exportSampling);
    form->addRow(contact);
    form->addRow(new QLabel(QObject::tr("The final state's search:")));
    form->addRow(QObject::tr("Start shapes:"), finalSamples);
    form->addRow(QObject::tr("Local searches:"), finalStarts);
    form->addRow(QObject::tr("Mean fold within ±:"), finalFold);
    form->addRow(QString(), mayMove);
    form->addRow(QObject::tr("Control values up to:"), controlValues);
    form->addRow(new QLabel(QObject::tr("Each key frame's shape search:")));
    const ShapeOptionRows rows(form, options.shape, false);
    addDialogButtons(dialog, form, QObject::tr("Generate"));
    if (dialog.exec() != QDialog::Accepted) {
        return false;
    }
    MotionGenerationOptions chosen = options;
    chosen.meanGapTolerance = mean->value();
    chosen.maxGapTolerance = max->value();
    chosen.maxKeyFrames = keys->value();
    chosen.gap = material->isChecked() ? GapDefinition::Material : GapDefinition::PointToPolyline;
    chosen.verifyAtExportSampling = exportSampling->isChecked();
    chosen.finalGlobalSamples = finalSamples->value();
    chosen.finalLocalStarts = finalStarts->value();
    chosen.finalMeanFoldTolerance = finalFold->value() * kDegree;
    chosen.maxControlValues = controlValues->value();
    chosen.finalFoldMayMove = mayMove->isChecked();
    chosen.shape = rows.read();
    if (!optionsUsable(parent, [&chosen] { chosen.validate(); })) {
        return false;
    }
    options = chosen;
    QSettings settings;
    settings.beginGroup("motionGeneration");
    settings.setValue("meanGapTolerance", chosen.meanGapTolerance);
    settings.setValue("maxGapTolerance", chosen.maxGapTolerance);
    settings.setValue("maxKeyFrames", chosen.maxKeyFrames);
    settings.setValue("materialGap", chosen.gap == GapDefinition::Material);
    settings.setValue("finalGlobalSamples", chosen.finalGlobalSamples);
    settings.setValue("finalLocalStarts", chosen.finalLocalStarts);
    settings.setValue("finalMeanFoldTolerance", chosen.finalMeanFoldTolerance);
    settings.setValue("maxControlValues", chosen.maxControlValues);
    settings.setValue("finalFoldMayMove", chosen.finalFoldMayMove);
    settings.setValue("verifyAtExportSampling", chosen.verifyAtExportSampling);
    writeShapeOptions(settings, chosen.shape);
    return true;
}

RepairOptions rememberedRepairOptions() {
    QSettings settings;
    settings.beginGroup("repair");
    RepairOptions options;
    options.foldBand =
        settings.value("foldBandDeg", options.foldBand / kDegree).toDouble() * kDegree;
    options.freeFold = settings.value("freeFold", options.freeFold).toBool();
    options.allowRim = settings.value("allowRim", options.allowRim).toBool();
    options.allowSegmentCount =
        settings.value("allowSegmentCount", options.allowSegmentCount).toBool();
    options.generation = rememberedGenerationOptions();
    try {
        options.validate();
    } catch (const Error&) {
        RepairOptions defaults;
        defaults.generation = options.generation;
        options = defaults;
    }
    return options;
}

bool askRepairOptions(QWidget* parent, RepairOptions& options) {
    QDialog dialog(parent);
    dialog.setObjectName("RepairOptionsDialog");
    dialog.setWindowTitle(QObject::tr("Make It Fold"));
    auto* form = new QFormLayout(&dialog);
    auto* intro = new QLabel(QObject::tr(
        "Search the crease patterns nearest to this one whose final state closes within Generate "
        "Motion's tolerances, with valid rulings and no collisions. The crease's curvature and "
        "start angle, the boundary creases' curvature and length may change; nearest means the "
        "flat creases move least (in mm, RMS). Up to three alternatives are shown to choose "
        "from; applying one is one undo step."));
    intro->setWordWrap(true);
    form->addRow(intro);
    auto* band = numberBox(options.foldBand / kDegree, 0.0, 90.0, 1, " °");
    band->setObjectName("RepairFoldBand");
    band->setToolTip(
        QObject::tr("The closed state's mean fold stays this close to the final key frame's"));
    auto* anyFold = new QCheckBox(QObject::tr("Any mean fold (40° up to the fold bound)"));
    anyFold->setObjectName("RepairAnyFold");
    anyFold->setChecked(options.freeFold);
    QObject::connect(anyFold, &QCheckBox::toggled, band, &QWidget::setDisabled);
    band->setDisabled(options.freeFold);
    auto* rim = new QCheckBox(QObject::tr("The rim may change (straight ↔ arc)"));
    rim->setObjectName("RepairAllowRim");
    rim->setChecked(options.allowRim);
    auto* segments = new QCheckBox(QObject::tr("The number of segments may change by one"));
    segments->setObjectName("RepairAllowSegments");
    segments->setChecked(options.allowSegmentCount);
    form->addRow(QObject::tr("Mean fold within ±:"), band);
    form->addRow(QString(), anyFold);
    form->addRow(QString(), rim);
    form->addRow(QString(), segments);
    addDialogButtons(dialog, form, QObject::tr("Search"));
    if (dialog.exec() != QDialog::Accepted) {
        return false;
    }
    RepairOptions chosen = options;
    chosen.foldBand = band->value() * kDegree;
    chosen.freeFold = anyFold->isChecked();
    chosen.allowRim = rim->isChecked();
    chosen.allowSegmentCount = segments->isChecked();
    if (!optionsUsable(parent, [&chosen] { chosen.validate(); })) {
        return false;
    }
    options = chosen;
    QSettings settings;
    settings.beginGroup("repair");
    settings.setValue("foldBandDeg", chosen.foldBand / kDegree);
    settings.setValue("freeFold", chosen.freeFold);
    settings.setValue("allowRim", chosen.allowRim);
    settings.setValue("allowSegmentCount", chosen.allowSegmentCount);
    return true;
}

}  // namespace rotafold::ui
