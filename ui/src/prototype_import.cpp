#include "rotafold/ui/prototype_import.h"

#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMainWindow>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QVBoxLayout>
#include <numbers>

#include "rotafold/error.h"
#include "rotafold/model/document.h"

namespace rotafold::ui {

namespace {

// "P1.txt" → "P1_m2m3.txt" beside it, as the prototype names its pose files.
QString poseFileFor(const QString& curve) {
    const QFileInfo info(curve);
    return info.dir().filePath(info.completeBaseName() + "_m2m3.txt");
}

QWidget* withBrowse(QLineEdit* field, QWidget* parent, const QString& title,
                    const QString& filter) {
    auto* row = new QWidget(parent);
    auto* layout = new QHBoxLayout(row);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* browse = new QPushButton(QObject::tr("Browse…"), row);
    layout->addWidget(field, 1);
    layout->addWidget(browse);
    QObject::connect(browse, &QPushButton::clicked, row, [field, parent, title, filter] {
        const QString path =
            QFileDialog::getOpenFileName(parent, title, QFileInfo(field->text()).path(), filter);
        if (!path.isEmpty()) {
            field->setText(path);
        }
    });
    return row;
}

}  // namespace

PrototypeImportDialog::PrototypeImportDialog(QWidget* parent) : QDialog(parent) {
    setObjectName("PrototypeImportDialog");
    setWindowTitle(tr("Import Research Prototype Files"));
    m_curve = new QLineEdit;
    m_curve->setObjectName("CurveFile");
    m_curve->setPlaceholderText(tr("P.txt: the curve-parameter file"));
    m_pose = new QLineEdit;
    m_pose->setObjectName("PoseFile");
    m_pose->setPlaceholderText(tr("P_m2m3.txt: the pose file (optional)"));
    m_segments = new QSpinBox;
    m_segments->setObjectName("Segments");
    m_segments->setRange(3, 64);
    m_segments->setValue(4);
    m_segments->setToolTip(tr("N: the imported crease becomes one of N segments around the axis"));
    m_report = new QPlainTextEdit;
    m_report->setObjectName("ImportReport");
    m_report->setReadOnly(true);
    m_report->setMinimumSize(520, 180);
    const QString text = tr("Prototype files (*.txt);;All files (*)");
    auto* form = new QFormLayout;
    form->addRow(tr("Curve parameters"),
                 withBrowse(m_curve, this, tr("Prototype curve-parameter file"), text));
    form->addRow(tr("Pose"), withBrowse(m_pose, this, tr("Prototype pose file"), text));
    form->addRow(tr("Segments N"), m_segments);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    m_ok = buttons->button(QDialogButtonBox::Ok);
    m_ok->setText(tr("Import"));
    m_ok->setEnabled(false);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(new QLabel(tr("How the files map onto a Rotafold project:")));
    layout->addWidget(m_report, 1);
    layout->addWidget(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_curve, &QLineEdit::textChanged, this, [this](const QString& path) {
        // The prototype's own convention for the pose file's name.
        if (m_pose->text().isEmpty() && QFileInfo::exists(poseFileFor(path))) {
            m_pose->setText(poseFileFor(path));
        }
        preview();
    });
    connect(m_pose, &QLineEdit::textChanged, this, &PrototypeImportDialog::preview);
    connect(m_segments, &QSpinBox::valueChanged, this, &PrototypeImportDialog::preview);
}

void PrototypeImportDialog::preview() {
    m_imported.reset();
    m_ok->setEnabled(false);
    if (m_curve->text().isEmpty()) {
        m_report->setPlainText(tr("Choose the prototype's P*.txt file."));
        return;
    }
    try {
        const PrototypeCurve curve = readPrototypeCurve(m_curve->text().toStdString());
        std::optional<PrototypePose> pose;
        if (!m_pose->text().isEmpty()) {
            pose = readPrototypePose(m_pose->text().toStdString());
        }
        m_imported = importPrototype(curve, pose, m_segments->value());
        QString report = tr("%1 control points.\n").arg(curve.alpha.size());
        for (const std::string& note : m_imported->notes) {
            report += "• " + QString::fromStdString(note) + "\n";
        }
        m_report->setPlainText(report);
        m_ok->setEnabled(true);
    } catch (const Error& error) {
        m_report->setPlainText(tr("Not importable: %1").arg(QString::fromStdString(error.what())));
    }
}

QString importRulingFile(model::Document& document, const QString& path, bool* ok) {
    if (ok != nullptr) {
        *ok = false;
    }
    try {
        const RulingParameters design = readPrototypeRulings(path.toStdString());
        RulingFit fit;
        {
            // The key frame the frame may become and its design: one undo step.
            const model::Document::Gesture gesture(document);
            fit = document.setKeyFrameRulings(document.editableKeyFrame(), design);
        }
        if (ok != nullptr) {
            *ok = true;
        }
        return QObject::tr("Rulings of %1 set on frame %2; the fold meets them within %3°.")
            .arg(QFileInfo(path).fileName())
            .arg(document.currentFrame())
            .arg(fit.worstDeviation * 180.0 / std::numbers::pi, 0, 'f', 2);
    } catch (const Error& error) {
        return QObject::tr("The rulings of %1 are not applied: %2")
            .arg(QFileInfo(path).fileName(), QString::fromStdString(error.what()));
    }
}

void importPrototypeFiles(QMainWindow* window, model::Document& document) {
    PrototypeImportDialog dialog(window);
    if (dialog.exec() != QDialog::Accepted || !dialog.imported()) {
        return;
    }
    try {
        document.setProject(dialog.imported()->project, QString());
        window->statusBar()->showMessage(
            QObject::tr("Imported %1 (untitled: Save asks for a project file)")
                .arg(QFileInfo(dialog.curveFile()->text()).fileName()),
            8000);
    } catch (const Error& error) {
        QMessageBox::warning(window, QObject::tr("Import Research Prototype Files"),
                             QString::fromStdString(error.what()));
    }
}

void importRulingFileOfFrame(QMainWindow* window, model::Document& document) {
    const QString path =
        QFileDialog::getOpenFileName(window, QObject::tr("Prototype ruling file"), QString(),
                                     QObject::tr("Prototype ruling files (*.txt);;All files (*)"));
    if (path.isEmpty()) {
        return;
    }
    bool ok = false;
    const QString message = importRulingFile(document, path, &ok);
    if (ok) {
        window->statusBar()->showMessage(message, 8000);
    } else {
        QMessageBox::warning(window, QObject::tr("Import Prototype Ruling File"), message);
    }
}

}  // namespace rotafold::ui
