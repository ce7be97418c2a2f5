#include "rotafold/ui/control_panel.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <numbers>
#include <optional>

#include "rotafold/error.h"
#include "rotafold/model/document.h"
#include "wrapped_text.h"

namespace rotafold::ui {

namespace {
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

QDoubleSpinBox* makeField(double range, int decimals, const QString& suffix) {
    auto* field = new QDoubleSpinBox;
    field->setRange(-range, range);
    field->setDecimals(decimals);
    field->setSuffix(suffix);
    field->setKeyboardTracking(false);
    field->setMinimumWidth(90);  // lets the panel narrow with its dock
    field->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
    return field;
}
}  // namespace

ControlPanel::ControlPanel(model::Document* document, const QList<QAction*>& actions,
                           QWidget* parent)
    : QWidget(parent), m_document(document) {
    setObjectName("ControlPanel");
    auto* content = new QWidget;
    auto* layout = new QVBoxLayout(content);

    // The frame.
    auto* frameBox = new QGroupBox(tr("Current frame"));
    auto* frameForm = new QFormLayout(frameBox);
    m_frame = new QLabel;
    m_frame->setWordWrap(true);
    m_name = new QLineEdit;
    m_name->setObjectName("KeyFrameName");
    m_name->setToolTip(tr("The key frame's name (Enter renames it)"));
    m_name->setMinimumWidth(80);
    m_name->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    frameForm->addRow(m_frame);
    frameForm->addRow(tr("Key frame name"), m_name);
    connect(m_name, &QLineEdit::editingFinished, this, [this] {
        const int key = m_document->currentKeyFrame();
        if (key < 0 || m_refreshing) {
            return;
        }
        try {
            m_document->renameKeyFrame(key, m_name->text());
        } catch (const Error& error) {
            emit statusMessage(tr("Not renamed: %1").arg(QString::fromStdString(error.what())));
            refresh();
        }
    });
    layout->addWidget(frameBox);

    // Fold angle and torsion per control point.
    auto* profileBox = new QGroupBox(tr("Fold angle and torsion at the control points"));
    auto* profileLayout = new QVBoxLayout(profileBox);
    m_table = new QTableWidget(0, 2);
    m_table->setObjectName("ProfileTable");
    m_table->setHorizontalHeaderLabels({tr("ρ [°]"), tr("τ [1/mm]")});
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->horizontalHeader()->setMinimumSectionSize(60);
    m_table->verticalHeader()->setDefaultSectionSize(22);
    m_table->setMinimumHeight(140);
    m_table->setToolTip(tr("Double-click a value to edit it"));
    profileLayout->addWidget(m_table);
    connect(m_table, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (m_refreshing) {
            return;
        }
        bool ok = false;
        const double value = item->text().toDouble(&ok);
        if (!ok) {
            emit statusMessage(tr("“%1” is not a number").arg(item->text()));
            refresh();
            return;
        }
        const int point = item->row(), column = item->column();
        editCurrentFrame([this, point, column, value](int key) {
            if (column == 0) {
                m_document->setFoldAngle(key, point, value / kDegreesPerRadian);
            } else {
                m_document->setTorsion(key, point, value);
            }
        });
    });
    layout->addWidget(profileBox);

    // The ruling angles at the ruling control points (MATH.md §1.9).
    auto* rulingBox = new QGroupBox(tr("Rulings at the ruling control points"));
    auto* rulingLayout = new QVBoxLayout(rulingBox);
    m_rulingForm = new QLabel;
    m_rulingForm->setObjectName("RulingForm");
    m_rulingForm->setWordWrap(true);
    m_rulingTable = new QTableWidget(0, 3);
    m_rulingTable->setObjectName("RulingTable");
    m_rulingTable->setHorizontalHeaderLabels({tr("s [mm]"), tr("left β [°]"), tr("right β [°]")});
    m_rulingTable->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_rulingTable->horizontalHeader()->setMinimumSectionSize(60);
    m_rulingTable->verticalHeader()->setDefaultSectionSize(22);
    m_rulingTable->setMinimumHeight(140);
    m_rulingTable->setToolTip(
        tr("Ruling angles from the crease tangent towards each side. Editing one designs the "
           "frame by its rulings: the fold angle and torsion follow."));
    m_rulingPoints = new QSpinBox;
    m_rulingPoints->setObjectName("RulingControlPoints");
    m_rulingPoints->setRange(0, kMaxRulingControlPoints);
    m_rulingPoints->setKeyboardTracking(false);
    m_rulingPoints->setToolTip(
        tr("How many rulings a side the design by rulings uses (default: "
           "twice the fold's control values less one)"));
    auto* foldForm = new QToolButton;
    m_foldForm = new QAction(tr("Design by fold angle and torsion"), this);
    m_foldForm->setObjectName("UseFoldForm");
    m_foldForm->setToolTip(tr("Keep this key frame's fold and drop its ruling design"));
    foldForm->setDefaultAction(m_foldForm);
    foldForm->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    auto* pointsForm = new QFormLayout;
    pointsForm->addRow(tr("Ruling control points"), m_rulingPoints);
    rulingLayout->addWidget(m_rulingForm);
    rulingLayout->addWidget(m_rulingTable);
    rulingLayout->addLayout(pointsForm);
    rulingLayout->addWidget(foldForm);
    connect(m_rulingTable, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (m_refreshing || item->column() == 0) {
            return;
        }
        bool ok = false;
        const double degrees = item->text().toDouble(&ok);
        if (!ok) {
            emit statusMessage(tr("“%1” is not a number").arg(item->text()));
            refresh();
            return;
        }
        const RulingHandle handle{item->row(), item->column() == 1 ? Side::Left : Side::Right};
        editCurrentFrame([this, handle, degrees](int key) {
            m_document->setRuling(key, handle, degrees / kDegreesPerRadian);
        });
    });
    connect(m_rulingPoints, &QSpinBox::valueChanged, this, [this](int count) {
        if (m_refreshing) {
            return;
        }
        try {
            m_document->setRulingControlPoints(count);
        } catch (const Error& error) {
            emit statusMessage(tr("Not applied: %1").arg(QString::fromStdString(error.what())));
            refreshSettings();
        }
    });
    connect(m_foldForm, &QAction::triggered, this, [this] {
        const int key = m_document->currentKeyFrame();
        if (key >= 0) {
            m_document->clearKeyFrameRulings(key);
        }
    });
    layout->addWidget(rulingBox);

    // The pose in the reduced form of MATH.md §5.3.
    auto* poseBox = new QGroupBox(tr("Pose of segment 0"));
    auto* poseGrid = new QGridLayout(poseBox);
    const QStringList names = {tr("tilt a"),   tr("tilt b"),   tr("turn ψ"),
                               tr("shift x′"), tr("shift y′"), tr("lift z")};
    for (int k = 0; k < 6; ++k) {
        m_pose[k] = k < 3 ? makeField(360.0, 3, tr(" °")) : makeField(10000.0, 3, tr(" mm"));
        m_pose[k]->setObjectName(QString("Pose%1").arg(k));
        poseGrid->addWidget(new QLabel(names[k]), k % 3, (k / 3) * 2);
        poseGrid->addWidget(m_pose[k], k % 3, (k / 3) * 2 + 1);
        connect(m_pose[k], &QDoubleSpinBox::valueChanged, this, &ControlPanel::editPose);
    }
    poseGrid->setColumnStretch(1, 1);
    poseGrid->setColumnStretch(3, 1);
    poseBox->setToolTip(
        tr("R = Rz(ψ)·Rx(a)·Ry(b), t = Rz(ψ)·(x′, y′, 0) + (0, 0, z) (MATH.md "
           "§5.3). ψ and z only turn and lift the whole model; a, b, x′, y′ "
           "change how the segments meet."));
    layout->addWidget(poseBox);

    // Motion settings.
    auto* motionBox = new QGroupBox(tr("Motion"));
    auto* motionForm = new QFormLayout(motionBox);
    m_interpolation = new QComboBox;
    m_interpolation->setObjectName("Interpolation");
    m_interpolation->addItem(tr("Linear"), static_cast<int>(Interpolation::Linear));
    m_interpolation->addItem(tr("Monotone cubic"), static_cast<int>(Interpolation::MonotoneCubic));
    m_optimiseEveryFrame = new QCheckBox(tr("Optimise the pose of every frame"));
    m_frameCount = new QSpinBox;
    m_frameCount->setRange(1, kMaxFrameCount);
    m_frameCount->setKeyboardTracking(false);
    m_samples = new QSpinBox;
    m_samples->setObjectName("EditSamples");
    m_samples->setRange(11, 2001);
    m_samples->setKeyboardTracking(false);
    m_samples->setToolTip(
        tr("Crease samples n while editing (exports use the project's export "
           "sampling)"));
    m_paperThickness = makeField(kMaxPaperThickness, 3, tr(" mm"));
    m_paperThickness->setObjectName("PaperThickness");
    m_paperThickness->setMinimum(0.0);
    m_paperThickness->setSingleStep(0.05);
    m_paperThickness->setToolTip(
        tr("The sheet's thickness: faces that cross each other by less (where two segments meet "
           "with a small gap, or layers folded flat) touch rather than collide"));
    motionForm->addRow(tr("Interpolation"), m_interpolation);
    motionForm->addRow(m_optimiseEveryFrame);
    motionForm->addRow(tr("Frames"), m_frameCount);
    motionForm->addRow(tr("Sampling density n"), m_samples);
    motionForm->addRow(tr("Paper thickness"), m_paperThickness);
    auto guarded = [this](const std::function<void()>& edit) {
        if (m_refreshing) {
            return;
        }
        try {
            edit();
        } catch (const Error& error) {
            emit statusMessage(tr("Not applied: %1").arg(QString::fromStdString(error.what())));
            refreshSettings();
        }
    };
    connect(m_interpolation, &QComboBox::currentIndexChanged, this, [this, guarded](int index) {
        guarded([this, index] {
            m_document->setInterpolation(
                static_cast<Interpolation>(m_interpolation->itemData(index).toInt()));
        });
    });
    connect(m_optimiseEveryFrame, &QCheckBox::toggled, this, [this, guarded](bool on) {
        guarded([this, on] { m_document->setOptimisePoseEveryFrame(on); });
    });
    connect(m_frameCount, &QSpinBox::valueChanged, this, [this, guarded](int frames) {
        guarded([this, frames] { m_document->setFrameCount(frames); });
    });
    connect(m_paperThickness, &QDoubleSpinBox::valueChanged, this,
            [this, guarded](double thickness) {
                guarded([this, thickness] { m_document->setPaperThickness(thickness); });
            });
    connect(m_samples, &QSpinBox::valueChanged, this, [this, guarded](int samples) {
        guarded([this, samples] { m_document->setEditCreaseSamples(samples); });
    });
    layout->addWidget(motionBox);

    // Actions as buttons.
    auto* actionBox = new QGroupBox(tr("Work"));
    auto* actionLayout = new QVBoxLayout(actionBox);
    for (QAction* action : actions) {
        auto* button = new QToolButton;
        button->setDefaultAction(action);
        button->setToolButtonStyle(Qt::ToolButtonTextOnly);
        button->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
        actionLayout->addWidget(button);
    }
    layout->addWidget(actionBox);

    // Metrics.
    auto* metricsBox = new QGroupBox(tr("Metrics of this frame"));
    auto* metricsLayout = new QVBoxLayout(metricsBox);
    // Rewritten at every edit of a drag: a WrappedText, which does not relayout the panel.
    m_metrics = new WrappedText;
    m_metrics->setObjectName("FrameMetrics");
    metricsLayout->addWidget(m_metrics);
    layout->addWidget(metricsBox);
    layout->addStretch(1);

    auto* scroll = new QScrollArea;
    scroll->setWidget(content);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);  // the content narrows instead
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    outer->addWidget(scroll);

    for (auto signal : {&model::Document::currentFrameChanged, &model::Document::keyFrameChanged,
                        &model::Document::keyFrameAdded, &model::Document::keyFrameRemoved}) {
        connect(m_document, signal, this, &ControlPanel::refresh);
    }
    for (auto signal :
         {&model::Document::patternChanged, &model::Document::currentFrameEvaluated}) {
        connect(m_document, signal, this, &ControlPanel::refresh);
    }
    for (auto signal :
         {&model::Document::projectReplaced, &model::Document::motionSettingsChanged}) {
        connect(m_document, signal, this, [this] {
            refreshSettings();
            refresh();
        });
    }
    if (m_document->keyFrameCount() > 0) {
        refreshSettings();
        refresh();
    }
}

void ControlPanel::editCurrentFrame(const std::function<void(int keyIndex)>& edit) {
    const int frame = m_document->currentFrame();
    if (m_document->currentKeyFrame() < 0 && m_confirm && !m_confirm(frame)) {
        refresh();
        return;
    }
    {
        // The key frame the edit may make and the edit: one undo step.
        const model::Document::Gesture gesture(*m_document);
        try {
            edit(m_document->editableKeyFrame());
        } catch (const Error& error) {
            emit statusMessage(tr("Not applied: %1").arg(QString::fromStdString(error.what())));
        }
    }
    refresh();
}

void ControlPanel::editPose() {
    if (m_refreshing) {
        return;
    }
    ReducedPose reduced;
    reduced.a = m_pose[0]->value() / kDegreesPerRadian;
    reduced.b = m_pose[1]->value() / kDegreesPerRadian;
    reduced.tx = m_pose[3]->value();
    reduced.ty = m_pose[4]->value();
    const SegmentPose pose =
        poseFromReduced(reduced, m_pose[2]->value() / kDegreesPerRadian, m_pose[5]->value());
    editCurrentFrame([this, pose](int key) { m_document->setPose(key, pose); });
}

void ControlPanel::refreshSettings() {
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    m_refreshing = true;
    const Project& project = m_document->project();
    m_interpolation->setCurrentIndex(project.motion.interpolation == Interpolation::Linear ? 0 : 1);
    m_optimiseEveryFrame->setChecked(project.motion.optimisePoseEveryFrame);
    m_frameCount->setValue(project.motion.frameCount);
    m_samples->setValue(project.editSampling.creaseSamples);
    m_paperThickness->setValue(project.motion.paperThickness);
    m_rulingPoints->setSpecialValueText(
        tr("default (%1)")
            .arg(2 * static_cast<int>(project.keyFrames[0].fold.foldAngle.size()) - 1));
    m_rulingPoints->setValue(project.rulingControlPoints);
    m_refreshing = false;
}

void ControlPanel::refreshRulings() {
    const Project& project = m_document->project();
    const int key = m_document->currentKeyFrame();
    const RulingParameters shown = m_document->currentRulings();
    const std::optional<RulingParameters> design =
        key >= 0 ? project.keyFrames[key].rulings : std::nullopt;
    const bool flat = m_document->currentFrameResult().state.fold.isFlat();
    if (design) {
        double worst = 0.0;
        for (std::size_t i = 0; i < shown.leftAngle.size(); ++i) {
            worst = std::max({worst, std::abs(shown.leftAngle[i] - design->leftAngle[i]),
                              std::abs(shown.rightAngle[i] - design->rightAngle[i])});
        }
        m_rulingForm->setText(tr("Designed by its rulings: the fold meets the design within "
                                 "%1°.")
                                  .arg(worst * kDegreesPerRadian, 0, 'f', 2));
    } else if (flat) {
        m_rulingForm->setText(
            tr("Flat: rulings do not determine how far flat paper is folded; "
               "give the frame a fold first."));
    } else {
        m_rulingForm->setText(
            tr("Designed by fold angle and torsion: these are its rulings. "
               "Editing one designs the frame by its rulings."));
    }
    m_foldForm->setEnabled(design.has_value());
    const double length = m_document->editBuilder().pattern().creaseLength();
    const int rows = static_cast<int>(shown.leftAngle.size());
    m_rulingTable->setRowCount(rows);
    for (int i = 0; i < rows; ++i) {
        const double values[3] = {rulingControlArcLength(i, rows, length),
                                  shown.leftAngle[i] * kDegreesPerRadian,
                                  shown.rightAngle[i] * kDegreesPerRadian};
        for (int column = 0; column < 3; ++column) {
            QTableWidgetItem* item = m_rulingTable->item(i, column);
            if (item == nullptr) {
                item = new QTableWidgetItem;
                m_rulingTable->setItem(i, column, item);
            }
            item->setFlags(column == 0 || flat
                               ? Qt::ItemIsSelectable | Qt::ItemIsEnabled
                               : Qt::ItemIsSelectable | Qt::ItemIsEditable | Qt::ItemIsEnabled);
            item->setText(QString::number(values[column], 'f', column == 0 ? 1 : 3));
        }
    }
}

void ControlPanel::refresh() {
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    // During a drag: the frame of the latest edit when the worker has it (currentFrameEvaluated).
    const FrameResult* ready = m_document->currentFrameResultIfReady();
    if (!ready) {
        return;
    }
    const FrameResult& result = *ready;
    m_refreshing = true;
    const Project& project = m_document->project();
    const int key = m_document->currentKeyFrame();
    const int frame = m_document->currentFrame();
    if (key >= 0) {
        m_frame->setText(tr("Frame %1: key frame %2 of %3")
                             .arg(frame)
                             .arg(key + 1)
                             .arg(project.keyFrames.size()));
        m_name->setText(QString::fromStdString(project.keyFrames[key].name));
    } else {
        const auto& s = result.state;
        m_frame->setText(
            s.interpolated()
                ? tr("Frame %1: interpolated between key frames at %2 and %3 — an edit makes it "
                     "a key frame")
                      .arg(frame)
                      .arg(project.keyFrames[s.previousKey].frame)
                      .arg(project.keyFrames[s.nextKey].frame)
                : tr("Frame %1: holds the nearest key frame — an edit makes it a key frame")
                      .arg(frame));
        m_name->clear();
    }
    m_name->setEnabled(key >= 0);
    const FoldParameters& fold = result.state.fold;
    const int rows = static_cast<int>(std::max(fold.foldAngle.size(), fold.torsion.size()));
    m_table->setRowCount(rows);
    for (int j = 0; j < rows; ++j) {
        for (int column = 0; column < 2; ++column) {
            const auto& values = column == 0 ? fold.foldAngle : fold.torsion;
            // Items are reused, not replaced: this runs inside the table's own itemChanged.
            QTableWidgetItem* item = m_table->item(j, column);
            if (item == nullptr) {
                item = new QTableWidgetItem;
                m_table->setItem(j, column, item);
            }
            if (j < static_cast<int>(values.size())) {
                item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEditable | Qt::ItemIsEnabled);
                item->setText(column == 0 ? QString::number(values[j] * kDegreesPerRadian, 'f', 3)
                                          : QString::number(values[j], 'g', 6));
            } else {
                item->setFlags(Qt::NoItemFlags);  // this profile has fewer control points
                item->setText(QString());
            }
        }
    }
    refreshRulings();
    double psi = 0.0, tz = 0.0;
    const ReducedPose reduced = reducedFromPose(result.pose, &psi, &tz);
    const double values[6] = {reduced.a * kDegreesPerRadian,
                              reduced.b * kDegreesPerRadian,
                              psi * kDegreesPerRadian,
                              reduced.tx,
                              reduced.ty,
                              tz};
    for (int k = 0; k < 6; ++k) {
        const QSignalBlocker block(m_pose[k]);
        m_pose[k]->setValue(values[k]);
    }
    const FrameEvaluation& e = result.evaluation;
    const SegmentMetrics& m = e.metrics;
    QString pose = tr("key frame's own");
    if (result.poseOptimization) {
        pose = tr("re-optimised (%1 → %2 mm)")
                   .arg(result.poseOptimization->gapBefore, 0, 'f', 3)
                   .arg(result.poseOptimization->gapAfter, 0, 'f', 3);
    } else if (key < 0) {
        pose = tr("interpolated");
    }
    m_metrics->setText(
        tr("Gap to the neighbour: mean %1 mm, max %2 mm\nPose: %3\nQuad flatness ≤ %4 mm\n"
           "Angle sums within %5°\nIsometry ≤ %6 mm\nRulings: %7\nCollisions: %8")
            .arg(e.gap.mean, 0, 'f', 4)
            .arg(e.gap.max, 0, 'f', 3)
            .arg(pose)
            .arg(m.flatnessMax, 0, 'g', 2)
            .arg(m.angleSumErrorMax, 0, 'g', 2)
            .arg(m.isometryMax, 0, 'g', 2)
            .arg(m.valid() ? tr("valid")
                           : tr("%n crossing(s) — invalid", nullptr, m.rulingCrossingCount()))
            .arg(e.collisions.empty()
                     ? tr("none")
                     : tr("%n face pair(s), up to %1 mm deep", nullptr, e.collisions.modelPairCount)
                           .arg(e.collisions.maxDepth, 0, 'f', 3)));
    m_refreshing = false;
}

}  // namespace rotafold::ui
