#include "rotafold/ui/repair_dialog.h"

#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>
#include <numbers>

#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/ui/viewport_3d.h"

namespace rotafold::ui {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

QString changeText(const PatternChange& change) {
    if (change.unit.empty() && change.from == change.to) {
        return QString::fromStdString(change.what);  // e.g. "rim: straight → arc"
    }
    const bool whole = change.unit.empty();
    return QObject::tr("%1: %2 → %3 %4")
        .arg(QString::fromStdString(change.what))
        .arg(change.from, 0, 'g', whole ? 3 : 4)
        .arg(change.to, 0, 'g', whole ? 3 : 4)
        .arg(QString::fromStdString(change.unit));
}

QString itemText(int number, const RepairAlternative& a) {
    return QObject::tr("%1. %2: moved %3 mm, closes at %4°")
        .arg(number)
        .arg(QString::fromStdString(a.family))
        .arg(a.distance, 0, 'f', 1)
        .arg(a.state.meanFold / kDegree, 0, 'f', 1);
}

}  // namespace

RepairDialog::RepairDialog(Repair repair, QWidget* parent)
    : QDialog(parent), m_repair(std::move(repair)) {
    setObjectName("RepairDialog");
    setWindowTitle(tr("Make It Fold"));
    auto* layout = new QVBoxLayout(this);
    m_summary = new QLabel(QString::fromStdString(m_repair.summary()));
    m_summary->setObjectName("RepairSummary");
    m_summary->setWordWrap(true);
    layout->addWidget(m_summary);
    auto* row = new QHBoxLayout;
    auto* column = new QVBoxLayout;
    m_list = new QListWidget;
    m_list->setObjectName("RepairAlternatives");
    m_list->setWordWrap(true);
    m_list->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    for (std::size_t k = 0; k < m_repair.alternatives.size(); ++k) {
        m_list->addItem(itemText(static_cast<int>(k) + 1, m_repair.alternatives[k]));
    }
    m_list->setVisible(!m_repair.alternatives.empty());
    column->addWidget(m_list);
    m_details = new QLabel;
    m_details->setObjectName("RepairDetails");
    m_details->setWordWrap(true);
    m_details->setTextInteractionFlags(Qt::TextSelectableByMouse);
    column->addWidget(m_details, 1);
    row->addLayout(column, 1);
    m_preview = new Viewport3D;
    m_preview->setObjectName("RepairPreview");
    m_preview->setMinimumSize(360, 320);
    m_preview->setVisible(!m_repair.alternatives.empty());
    row->addWidget(m_preview, 1);
    layout->addLayout(row, 1);

    auto* buttons = new QDialogButtonBox;
    m_apply = buttons->addButton(tr("&Apply"), QDialogButtonBox::AcceptRole);
    m_apply->setObjectName("ApplyRepair");
    m_apply->setToolTip(
        tr("Replace the crease pattern and the key frames by this alternative "
           "(its closed state becomes the final key frame); Edit ▸ Undo "
           "restores the design"));
    m_applyAndGenerate =
        buttons->addButton(tr("Apply and &Generate Motion"), QDialogButtonBox::AcceptRole);
    m_applyAndGenerate->setObjectName("ApplyRepairAndGenerate");
    QPushButton* close = buttons->addButton(QDialogButtonBox::Close);
    close->setObjectName("CloseRepair");
    const bool any = !m_repair.alternatives.empty();
    m_apply->setVisible(any);
    m_applyAndGenerate->setVisible(any);
    layout->addWidget(buttons);
    connect(m_apply, &QPushButton::clicked, this, [this] {
        m_generate = false;
        accept();
    });
    connect(m_applyAndGenerate, &QPushButton::clicked, this, [this] {
        m_generate = true;
        accept();
    });
    connect(close, &QPushButton::clicked, this, &QDialog::reject);
    connect(m_list, &QListWidget::currentRowChanged, this, &RepairDialog::showAlternative);
    if (any) {
        m_list->setCurrentRow(0);
        m_applyAndGenerate->setDefault(true);
    } else {
        close->setDefault(true);
        const RepairAlternative* best = m_repair.leastOpen ? &*m_repair.leastOpen : nullptr;
        m_details->setText(best ? tr("The least open pattern found:\n%1")
                                      .arg(QString::fromStdString(best->describe()))
                                : QString());
    }
    resize(900, 520);
}

int RepairDialog::chosenAlternative() const {
    return m_repair.alternatives.empty() ? -1 : m_list->currentRow();
}

QString RepairDialog::detailsText() const {
    return m_details->text();
}

void RepairDialog::showAlternative(int index) {
    if (index < 0 || index >= static_cast<int>(m_repair.alternatives.size())) {
        return;
    }
    const RepairAlternative& a = m_repair.alternatives[static_cast<std::size_t>(index)];
    QString text = tr("Changes:");
    for (const PatternChange& change : a.changes) {
        text += "\n  " + changeText(change);
    }
    text += tr("\n\nThe flat creases move %1 mm RMS, %2 mm at most.")
                .arg(a.distance, 0, 'f', 2)
                .arg(a.maxDisplacement, 0, 'f', 2);
    text += tr("\nIts final state closes at a mean fold of %1°: mean gap %2 mm, largest %3 mm, "
               "%4 ruling crossings, %5.")
                .arg(a.state.meanFold / kDegree, 0, 'f', 1)
                .arg(a.state.gap, 0, 'f', 3)
                .arg(a.state.maxGap, 0, 'f', 3)
                .arg(a.rulingCrossings)
                .arg(a.state.collisionDepth > 0.0 ? tr("colliding") : tr("no collisions"));
    m_details->setText(text);
    try {
        const Project& project = a.project;
        const SegmentBuilder builder = makeBuilder(project, project.editSampling);
        const KeyFrame& final = project.keyFrames.back();
        m_preview->showSegments(builder.pattern(), builder.build(final.fold), final.pose);
        m_preview->resetCamera();
    } catch (const Error& error) {
        m_details->setText(text + tr("\n\n(The preview failed: %1)").arg(error.what()));
    }
}

}  // namespace rotafold::ui
