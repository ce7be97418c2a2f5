#include "rotafold/ui/export_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QStackedWidget>
#include <QVBoxLayout>

namespace rotafold::ui {

namespace {

using Kind = ExportRequest::Kind;

struct KindInfo {
    Kind kind;
    const char* title;
    int page;  // 0 none, 1 crease pattern, 2 animation, 3 chart, 4 mesh
    bool frames;
};

const KindInfo kKinds[] = {
    {Kind::Fold, QT_TRANSLATE_NOOP("ExportDialog", "FOLD 1.2 (crease pattern and folded frames)"),
     4, true},
    {Kind::Mesh, QT_TRANSLATE_NOOP("ExportDialog", "3D mesh of the folded paper"), 4, true},
    {Kind::CreasePattern, QT_TRANSLATE_NOOP("ExportDialog", "Crease pattern to print or cut (1:1)"),
     1, false},
    {Kind::Animation, QT_TRANSLATE_NOOP("ExportDialog", "Animation of the motion"), 2, true},
    {Kind::MetricsTable,
     QT_TRANSLATE_NOOP("ExportDialog", "Table of the metrics of every frame (CSV)"), 0, false},
    {Kind::ParametersTable,
     QT_TRANSLATE_NOOP("ExportDialog", "Table of fold angle and torsion per control point (CSV)"),
     0, false},
    {Kind::MetricsChart, QT_TRANSLATE_NOOP("ExportDialog", "Metrics chart (image)"), 3, false},
};

const KindInfo& infoOf(Kind kind) {
    for (const KindInfo& info : kKinds) {
        if (info.kind == kind) {
            return info;
        }
    }
    return kKinds[0];
}

QString formatTitle(const QString& extension) {
    static const QHash<QString, QString> titles = {
        {"fold", "FOLD (.fold)"},        {"obj", "Wavefront OBJ (.obj)"},
        {"ply", "PLY, binary (.ply)"},   {"stl", "STL, binary (.stl)"},
        {"gltf", "glTF 2.0 (.gltf)"},    {"glb", "glTF 2.0 binary (.glb)"},
        {"pdf", "PDF (.pdf)"},           {"svg", "SVG (.svg)"},
        {"gif", "Animated GIF (.gif)"},  {"mp4", "Video, H.264 (.mp4)"},
        {"webm", "Video, VP9 (.webm)"},  {"mkv", "Video, H.264 in Matroska (.mkv)"},
        {"ogv", "Video, Theora (.ogv)"}, {"png", "PNG"},
        {"csv", "CSV (.csv)"},
    };
    return titles.value(extension, extension);
}

struct PageChoice {
    const char* name;  // as pageSetupFromName takes it
    const char* title;
};
const PageChoice kPages[] = {
    {"A4", "A4"},        {"A3", "A3"},           {"A2", "A2"},
    {"A1", "A1"},        {"A0", "A0"},           {"Letter", "Letter"},
    {"Legal", "Legal"},  {"Tabloid", "Tabloid"}, {"fit", "Fit to the sheet"},
    {"custom", "Custom"}};

QString withExtension(const QString& path, const QString& extension) {
    const QFileInfo info(path);
    return QDir(info.path()).filePath(info.completeBaseName() + "." + extension);
}

}  // namespace

QStringList exportSuffixes(Kind kind) {
    QStringList extensions;
    for (const std::string& extension : rotafold::exportExtensions(kind)) {
        extensions << QString::fromStdString(extension);
    }
    return extensions;
}

ExportJob exportJob(const ExportRequest& request, const Project& project, int current) {
    ExportJob job;
    job.kind = request.kind;
    job.path = request.path.toStdString();
    job.sampling = project.exportSampling;
    job.creator = "Rotafold " ROTAFOLD_VERSION;
    switch (request.kind) {
        case Kind::CreasePattern:
            job.frames = {current};  // the rulings of the frame on screen
            break;
        case Kind::Fold:
        case Kind::Mesh:
        case Kind::Animation:
            switch (request.frames) {
                case ExportRequest::Frames::Current:
                    job.frames = {current};
                    break;
                case ExportRequest::Frames::KeyFrames:
                    for (int k = 0; k < static_cast<int>(project.keyFrames.size()); ++k) {
                        job.keyFrames.push_back(k);
                    }
                    break;
                case ExportRequest::Frames::All:
                    for (int f = 0; f < project.motion.frameCount; ++f) {
                        job.frames.push_back(f);
                    }
                    break;
            }
            break;
        case Kind::MetricsTable:
        case Kind::ParametersTable:
        case Kind::MetricsChart:
            break;  // every frame
    }
    job.page = request.page;
    job.style = request.style;
    job.rulings = request.rulings;
    job.chartWidthMm = request.chartWidthMm;
    job.chartHeightMm = request.chartHeightMm;
    job.dotsPerInch = request.dotsPerInch;
    job.animation.width = request.width;
    job.animation.height = request.height;
    job.animation.framesPerSecond = request.framesPerSecond;
    job.mesh = request.meshLayout;
    job.sheet.edgeLength = request.edgeLengthMm;
    job.sheet.isometryTolerance = request.isometryToleranceMm;
    const QString extension = QFileInfo(request.path).suffix().toLower();
    const bool solidFormat = extension == "obj" || extension == "ply" || extension == "stl";
    job.thicknessMm = request.kind == Kind::Mesh && request.meshLayout == MeshLayout::Sheet &&
                              solidFormat && request.thicken
                          ? request.thicknessMm
                          : 0.0;
    job.creaseLines = request.creaseLines;
    return job;
}

ExportDialog::ExportDialog(const QString& folder, const QString& baseName, QWidget* parent)
    : QDialog(parent), m_folder(folder), m_baseName(baseName) {
    setObjectName("ExportDialog");
    setWindowTitle(tr("Export"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    m_kind = new QComboBox;
    m_kind->setObjectName("ExportKind");
    for (const KindInfo& info : kKinds) {
        m_kind->addItem(tr(info.title), static_cast<int>(info.kind));
    }
    form->addRow(tr("&Export:"), m_kind);
    m_format = new QComboBox;
    m_format->setObjectName("ExportFormat");
    form->addRow(tr("&Format:"), m_format);
    m_frames = new QComboBox;
    m_frames->setObjectName("ExportFrames");
    m_frames->addItem(tr("The current frame"), static_cast<int>(ExportRequest::Frames::Current));
    m_frames->addItem(tr("The key frames"), static_cast<int>(ExportRequest::Frames::KeyFrames));
    m_frames->addItem(tr("Every frame of the motion"),
                      static_cast<int>(ExportRequest::Frames::All));
    m_frames->setToolTip(
        tr("Meshes and PNG sequences of several frames are numbered files "
           "(name-0060.obj …)"));
    form->addRow(tr("F&rames:"), m_frames);
    layout->addLayout(form);

    m_pages = new QStackedWidget;
    m_pages->addWidget(new QWidget);
    // Crease pattern.
    auto* print = new QWidget;
    auto* printForm = new QFormLayout(print);
    printForm->setContentsMargins(0, 0, 0, 0);
    m_pageSize = new QComboBox;
    m_pageSize->setObjectName("ExportPageSize");
    for (const PageChoice& page : kPages) {
        m_pageSize->addItem(tr(page.title), QString(page.name));
    }
    auto makeLength = [](double value, double maximum, const QString& name) {
        auto* box = new QDoubleSpinBox;
        box->setObjectName(name);
        box->setRange(0.0, maximum);
        box->setDecimals(1);
        box->setSuffix(" mm");
        box->setValue(value);
        return box;
    };
    m_pageWidth = makeLength(210.0, 5000.0, "ExportPageWidth");
    m_pageHeight = makeLength(297.0, 5000.0, "ExportPageHeight");
    auto* custom = new QHBoxLayout;
    custom->addWidget(m_pageWidth);
    custom->addWidget(new QLabel("×"));
    custom->addWidget(m_pageHeight);
    m_landscape = new QCheckBox(tr("&Landscape"));
    m_landscape->setObjectName("ExportLandscape");
    m_margin = makeLength(10.0, 100.0, "ExportMargin");
    m_overlap = makeLength(10.0, 100.0, "ExportOverlap");
    m_overlap->setToolTip(
        tr("When the sheet needs several pages, each repeats this much of its "
           "neighbours, to trim and tape them edge to edge"));
    m_style = new QComboBox;
    m_style->setObjectName("ExportStyle");
    m_style->addItem(tr("Mountain red, valley blue"),
                     static_cast<int>(MountainValleyStyle::Colour));
    m_style->addItem(tr("Black: valley dashed, mountain dash-dot-dot"),
                     static_cast<int>(MountainValleyStyle::Dashes));
    m_rulings = new QCheckBox(tr("Draw the &rulings of the current frame"));
    m_rulings->setObjectName("ExportRulings");
    printForm->addRow(tr("&Page:"), m_pageSize);
    printForm->addRow(tr("Size:"), custom);
    printForm->addRow(QString(), m_landscape);
    printForm->addRow(tr("&Margins:"), m_margin);
    printForm->addRow(tr("&Overlap:"), m_overlap);
    printForm->addRow(tr("&Creases:"), m_style);
    printForm->addRow(QString(), m_rulings);
    m_pages->addWidget(print);
    // Animation.
    auto* animation = new QWidget;
    auto* animationForm = new QFormLayout(animation);
    animationForm->setContentsMargins(0, 0, 0, 0);
    m_width = new QSpinBox;
    m_width->setObjectName("ExportWidth");
    m_height = new QSpinBox;
    m_height->setObjectName("ExportHeight");
    for (QSpinBox* box : {m_width, m_height}) {
        box->setRange(16, 8192);
        box->setSuffix(tr(" px"));
    }
    m_width->setValue(960);
    m_height->setValue(720);
    auto* size = new QHBoxLayout;
    size->addWidget(m_width);
    size->addWidget(new QLabel("×"));
    size->addWidget(m_height);
    m_fps = new QDoubleSpinBox;
    m_fps->setObjectName("ExportFps");
    m_fps->setRange(1.0, 120.0);
    m_fps->setDecimals(1);
    m_fps->setSuffix(tr(" frames/s"));
    m_fps->setValue(24.0);
    m_currentView = new QCheckBox(tr("From the 3D view's &camera (otherwise the default view)"));
    m_currentView->setObjectName("ExportCurrentView");
    m_currentView->setChecked(true);
    animationForm->addRow(tr("&Size:"), size);
    animationForm->addRow(tr("Frame &rate:"), m_fps);
    animationForm->addRow(QString(), m_currentView);
    animationForm->addRow(
        new QLabel(tr("The view's display options (other segments, rulings, "
                      "gap colours) apply. A video needs an even size.")));
    m_pages->addWidget(animation);
    // Chart.
    auto* chart = new QWidget;
    auto* chartForm = new QFormLayout(chart);
    chartForm->setContentsMargins(0, 0, 0, 0);
    m_chartWidth = makeLength(160.0, 2000.0, "ExportChartWidth");
    m_chartHeight = makeLength(90.0, 2000.0, "ExportChartHeight");
    m_chartWidth->setMinimum(60.0);
    m_chartHeight->setMinimum(40.0);
    auto* chartSize = new QHBoxLayout;
    chartSize->addWidget(m_chartWidth);
    chartSize->addWidget(new QLabel("×"));
    chartSize->addWidget(m_chartHeight);
    m_dpi = new QDoubleSpinBox;
    m_dpi->setObjectName("ExportDpi");
    m_dpi->setRange(30.0, 1200.0);
    m_dpi->setDecimals(0);
    m_dpi->setSuffix(tr(" dpi (PNG)"));
    m_dpi->setValue(150.0);
    chartForm->addRow(tr("&Size:"), chartSize);
    chartForm->addRow(tr("&Resolution:"), m_dpi);
    m_pages->addWidget(chart);
    // Mesh: FOLD and the 3D meshes.
    auto* mesh = new QWidget;
    auto* meshForm = new QFormLayout(mesh);
    meshForm->setContentsMargins(0, 0, 0, 0);
    m_meshLayout = new QComboBox;
    m_meshLayout->setObjectName("ExportMeshLayout");
    m_meshLayout->addItem(tr("One sheet whose vertices move"), static_cast<int>(MeshLayout::Sheet));
    m_meshLayout->addItem(tr("Each segment's own mesh in each frame"),
                          static_cast<int>(MeshLayout::Pieces));
    m_meshLayout->setToolTip(
        tr("One sheet: one triangulation of the whole paper, the same in every frame, stitched "
           "along the boundary creases (a glTF holds all frames as one animation). Pieces: "
           "each segment's ruling-aligned mesh, which changes from frame to frame."));
    m_edgeLength = makeLength(4.0, 100.0, "ExportEdgeLength");
    m_edgeLength->setMinimum(0.2);
    m_edgeLength->setToolTip(
        tr("Inside the paper; half of it along the creases, and finer where "
           "the frames bend the paper"));
    m_isometryTolerance = new QDoubleSpinBox;
    m_isometryTolerance->setObjectName("ExportIsometryTolerance");
    m_isometryTolerance->setDecimals(4);
    m_isometryTolerance->setRange(0.0001, 1.0);
    m_isometryTolerance->setSingleStep(0.0005);
    m_isometryTolerance->setSuffix(tr(" mm"));
    m_isometryTolerance->setValue(0.001);
    m_isometryTolerance->setToolTip(
        tr("The sheet is refined until no edge away from the seam is longer or shorter than the "
           "paper it spans by more than this"));
    m_thicken = new QCheckBox(tr("&Thicken into a closed solid for 3D printing"));
    m_thicken->setObjectName("ExportThicken");
    m_thickness = makeLength(0.1, 50.0, "ExportThickness");
    m_thickness->setMinimum(0.01);
    m_thickness->setDecimals(2);
    m_creaseLines = new QCheckBox(tr("Crease &lines in the glTF animation"));
    m_creaseLines->setObjectName("ExportCreaseLines");
    m_creaseLines->setChecked(true);
    m_meshFps = new QDoubleSpinBox;
    m_meshFps->setObjectName("ExportMeshFps");
    m_meshFps->setRange(1.0, 120.0);
    m_meshFps->setDecimals(1);
    m_meshFps->setSuffix(tr(" frames/s"));
    m_meshFps->setValue(24.0);
    auto* thickness = new QHBoxLayout;
    thickness->addWidget(m_thicken);
    thickness->addWidget(m_thickness);
    meshForm->addRow(tr("&Mesh:"), m_meshLayout);
    meshForm->addRow(tr("Ed&ge length:"), m_edgeLength);
    meshForm->addRow(tr("Is&ometry:"), m_isometryTolerance);
    meshForm->addRow(QString(), thickness);
    meshForm->addRow(QString(), m_creaseLines);
    meshForm->addRow(tr("glTF frame rate:"), m_meshFps);
    m_pages->addWidget(mesh);
    layout->addWidget(m_pages);

    auto* fileRow = new QHBoxLayout;
    m_path = new QLineEdit;
    m_path->setObjectName("ExportPath");
    auto* browseButton = new QPushButton(tr("&Browse…"));
    fileRow->addWidget(m_path, 1);
    fileRow->addWidget(browseButton);
    auto* fileForm = new QFormLayout;
    auto* fileLabel = new QLabel(tr("F&ile:"));
    fileLabel->setBuddy(m_path);
    fileForm->addRow(fileLabel, fileRow);
    layout->addLayout(fileForm);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("Export"));
    layout->addWidget(buttons);

    connect(m_kind, &QComboBox::currentIndexChanged, this, [this] { kindChanged(); });
    connect(m_format, &QComboBox::currentIndexChanged, this, [this] { formatChanged(); });
    connect(m_meshLayout, &QComboBox::currentIndexChanged, this, [this] { meshOptionsChanged(); });
    connect(m_thicken, &QCheckBox::toggled, this, [this] { meshOptionsChanged(); });
    connect(m_pageSize, &QComboBox::currentIndexChanged, this, [this] {
        const QString name = m_pageSize->currentData().toString();
        const bool customSize = name == "custom";
        m_pageWidth->setEnabled(customSize);
        m_pageHeight->setEnabled(customSize);
        m_landscape->setEnabled(name != "fit");
        m_overlap->setEnabled(name != "fit");
        if (!customSize && name != "fit") {
            const PageSetup setup = pageSetupFromName(name.toStdString());
            m_pageWidth->setValue(setup.widthMm);
            m_pageHeight->setValue(setup.heightMm);
        }
    });
    connect(browseButton, &QPushButton::clicked, this, [this] { browse(); });
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
        if (!m_path->text().trimmed().isEmpty()) {
            accept();
        }
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    m_path->setText(QDir(folder).filePath(baseName + ".fold"));
    kindChanged();
    emit m_pageSize->currentIndexChanged(0);
}

void ExportDialog::kindChanged() {
    const auto kind = static_cast<Kind>(m_kind->currentData().toInt());
    const KindInfo& info = infoOf(kind);
    m_pages->setCurrentIndex(info.page);
    m_frames->setEnabled(info.frames);
    // An animation of the current frame alone would be a still picture.
    if (kind == Kind::Animation && m_frames->currentIndex() == 0) {
        m_frames->setCurrentIndex(2);
    }
    const QSignalBlocker blocker(m_format);
    m_format->clear();
    for (const QString& extension : exportSuffixes(kind)) {
        QString title = formatTitle(extension);
        if (extension == "png") {
            title = kind == Kind::Animation ? tr("PNG sequence (.png, numbered)")
                                            : tr("PNG image (.png)");
        }
        m_format->addItem(title, extension);
    }
    formatChanged();
}

void ExportDialog::formatChanged() {
    const QString extension = m_format->currentData().toString();
    if (!extension.isEmpty()) {
        m_path->setText(withExtension(m_path->text(), extension));
    }
    meshOptionsChanged();
}

// Only what the chosen layout and format use is enabled: the sheet's resolution, a solid for
// OBJ, PLY and STL, crease lines and a frame rate for the glTF animation.
void ExportDialog::meshOptionsChanged() {
    const QString extension = m_format->currentData().toString();
    const bool sheet =
        static_cast<MeshLayout>(m_meshLayout->currentData().toInt()) == MeshLayout::Sheet;
    const bool gltf = extension == "gltf" || extension == "glb";
    const bool solid = sheet && (extension == "obj" || extension == "ply" || extension == "stl");
    m_edgeLength->setEnabled(sheet);
    m_isometryTolerance->setEnabled(sheet);
    m_thicken->setEnabled(solid);
    m_thickness->setEnabled(solid && m_thicken->isChecked());
    m_creaseLines->setEnabled(sheet && gltf);
    m_meshFps->setEnabled(sheet && gltf);
}

void ExportDialog::browse() {
    const QString extension = m_format->currentData().toString();
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export to"), m_path->text(),
                                     QString("%1 (*.%2)").arg(m_format->currentText(), extension));
    if (!path.isEmpty()) {
        m_path->setText(QFileInfo(path).suffix().isEmpty() ? path + "." + extension : path);
    }
}

ExportRequest ExportDialog::request() const {
    ExportRequest request;
    request.kind = static_cast<Kind>(m_kind->currentData().toInt());
    request.path = m_path->text().trimmed();
    request.frames = static_cast<ExportRequest::Frames>(m_frames->currentData().toInt());
    const QString page = m_pageSize->currentData().toString();
    if (page == "fit") {
        request.page.fitToDrawing = true;
    } else {
        request.page.widthMm = m_pageWidth->value();
        request.page.heightMm = m_pageHeight->value();
        if (m_landscape->isChecked()) {
            std::swap(request.page.widthMm, request.page.heightMm);
        }
    }
    request.page.marginMm = m_margin->value();
    request.page.overlapMm = m_overlap->value();
    request.style.mountainValley = static_cast<MountainValleyStyle>(m_style->currentData().toInt());
    request.rulings = m_rulings->isChecked();
    request.width = m_width->value();
    request.height = m_height->value();
    request.framesPerSecond = m_fps->value();
    request.fromCurrentView = m_currentView->isChecked();
    request.chartWidthMm = m_chartWidth->value();
    request.chartHeightMm = m_chartHeight->value();
    request.dotsPerInch = m_dpi->value();
    request.meshLayout = static_cast<MeshLayout>(m_meshLayout->currentData().toInt());
    request.edgeLengthMm = m_edgeLength->value();
    request.isometryToleranceMm = m_isometryTolerance->value();
    request.thicken = m_thicken->isChecked();
    request.thicknessMm = m_thickness->value();
    request.creaseLines = m_creaseLines->isChecked();
    if (request.kind == Kind::Mesh) {
        request.framesPerSecond = m_meshFps->value();
    }
    return request;
}

void ExportDialog::setRequest(const ExportRequest& request) {
    m_kind->setCurrentIndex(m_kind->findData(static_cast<int>(request.kind)));
    kindChanged();
    const QString extension = QFileInfo(request.path).suffix().toLower();
    const int format = m_format->findData(extension);
    if (format >= 0) {
        m_format->setCurrentIndex(format);
    }
    if (!request.path.isEmpty()) {
        m_path->setText(request.path);
    }
    m_frames->setCurrentIndex(m_frames->findData(static_cast<int>(request.frames)));
    if (request.page.fitToDrawing) {
        m_pageSize->setCurrentIndex(m_pageSize->findData(QString("fit")));
    } else {
        const bool landscape = request.page.widthMm > request.page.heightMm;
        const double w = std::min(request.page.widthMm, request.page.heightMm);
        const double h = std::max(request.page.widthMm, request.page.heightMm);
        int match = m_pageSize->findData(QString("custom"));
        for (const PageChoice& choice : kPages) {
            const QString name = choice.name;
            if (name == "fit" || name == "custom") {
                continue;
            }
            const PageSetup setup = pageSetupFromName(choice.name);
            if (std::abs(setup.widthMm - w) < 0.05 && std::abs(setup.heightMm - h) < 0.05) {
                match = m_pageSize->findData(name);
            }
        }
        m_pageSize->setCurrentIndex(match);
        m_pageWidth->setValue(w);
        m_pageHeight->setValue(h);
        m_landscape->setChecked(landscape);
    }
    m_margin->setValue(request.page.marginMm);
    m_overlap->setValue(request.page.overlapMm);
    m_style->setCurrentIndex(m_style->findData(static_cast<int>(request.style.mountainValley)));
    m_rulings->setChecked(request.rulings);
    m_width->setValue(request.width);
    m_height->setValue(request.height);
    m_fps->setValue(request.framesPerSecond);
    m_currentView->setChecked(request.fromCurrentView);
    m_chartWidth->setValue(request.chartWidthMm);
    m_chartHeight->setValue(request.chartHeightMm);
    m_dpi->setValue(request.dotsPerInch);
    m_meshLayout->setCurrentIndex(m_meshLayout->findData(static_cast<int>(request.meshLayout)));
    m_edgeLength->setValue(request.edgeLengthMm);
    m_isometryTolerance->setValue(request.isometryToleranceMm);
    m_thicken->setChecked(request.thicken);
    m_thickness->setValue(request.thicknessMm);
    m_creaseLines->setChecked(request.creaseLines);
    m_meshFps->setValue(request.framesPerSecond);
    meshOptionsChanged();
}

ExportRequest ExportDialog::remembered(const QString& folder, const QString& baseName) {
    QSettings settings;
    ExportRequest request;
    settings.beginGroup("export");
    request.kind = static_cast<Kind>(
        std::clamp(settings.value("kind", 0).toInt(), 0, static_cast<int>(Kind::MetricsChart)));
    const QStringList extensions = exportSuffixes(request.kind);
    QString extension = settings.value("extension", extensions.front()).toString();
    if (!extensions.contains(extension)) {
        extension = extensions.front();
    }
    request.path = QDir(folder).filePath(baseName + "." + extension);
    request.frames =
        static_cast<ExportRequest::Frames>(std::clamp(settings.value("frames", 1).toInt(), 0, 2));
    request.page.fitToDrawing = settings.value("page/fit", false).toBool();
    request.page.widthMm = settings.value("page/width", 210.0).toDouble();
    request.page.heightMm = settings.value("page/height", 297.0).toDouble();
    request.page.marginMm = settings.value("page/margin", 10.0).toDouble();
    request.page.overlapMm = settings.value("page/overlap", 10.0).toDouble();
    request.style.mountainValley = settings.value("page/dashes", false).toBool()
                                       ? MountainValleyStyle::Dashes
                                       : MountainValleyStyle::Colour;
    request.rulings = settings.value("page/rulings", false).toBool();
    request.width = settings.value("animation/width", 960).toInt();
    request.height = settings.value("animation/height", 720).toInt();
    request.framesPerSecond = settings.value("animation/fps", 24.0).toDouble();
    request.fromCurrentView = settings.value("animation/currentView", true).toBool();
    request.chartWidthMm = settings.value("chart/width", 160.0).toDouble();
    request.chartHeightMm = settings.value("chart/height", 90.0).toDouble();
    request.dotsPerInch = settings.value("chart/dpi", 150.0).toDouble();
    request.meshLayout =
        settings.value("mesh/pieces", false).toBool() ? MeshLayout::Pieces : MeshLayout::Sheet;
    request.edgeLengthMm = settings.value("mesh/edgeLength", 4.0).toDouble();
    request.isometryToleranceMm = settings.value("mesh/isometryTolerance", 1e-3).toDouble();
    request.thicken = settings.value("mesh/thicken", false).toBool();
    request.thicknessMm = settings.value("mesh/thickness", 0.1).toDouble();
    request.creaseLines = settings.value("mesh/creaseLines", true).toBool();
    return request;
}

void ExportDialog::remember(const ExportRequest& request) {
    QSettings settings;
    settings.beginGroup("export");
    settings.setValue("kind", static_cast<int>(request.kind));
    settings.setValue("extension", QFileInfo(request.path).suffix().toLower());
    settings.setValue("frames", static_cast<int>(request.frames));
    settings.setValue("page/fit", request.page.fitToDrawing);
    settings.setValue("page/width", request.page.widthMm);
    settings.setValue("page/height", request.page.heightMm);
    settings.setValue("page/margin", request.page.marginMm);
    settings.setValue("page/overlap", request.page.overlapMm);
    settings.setValue("page/dashes", request.style.mountainValley == MountainValleyStyle::Dashes);
    settings.setValue("page/rulings", request.rulings);
    settings.setValue("animation/width", request.width);
    settings.setValue("animation/height", request.height);
    settings.setValue("animation/fps", request.framesPerSecond);
    settings.setValue("animation/currentView", request.fromCurrentView);
    settings.setValue("chart/width", request.chartWidthMm);
    settings.setValue("chart/height", request.chartHeightMm);
    settings.setValue("chart/dpi", request.dotsPerInch);
    settings.setValue("mesh/pieces", request.meshLayout == MeshLayout::Pieces);
    settings.setValue("mesh/edgeLength", request.edgeLengthMm);
    settings.setValue("mesh/isometryTolerance", request.isometryToleranceMm);
    settings.setValue("mesh/thicken", request.thicken);
    settings.setValue("mesh/thickness", request.thicknessMm);
    settings.setValue("mesh/creaseLines", request.creaseLines);
}

}  // namespace rotafold::ui
