#include "rotafold/model/document.h"

#include <QFileInfo>

#include "rotafold/error.h"
#include "rotafold/project_file.h"

namespace rotafold::model {

Document::Document(QObject* parent) : QObject(parent) {}

Document::~Document() = default;

QString Document::displayName() const {
    return m_filePath.isEmpty() ? tr("untitled") : QFileInfo(m_filePath).fileName();
}

void Document::open(const QString& path) {
    Project project = readProjectFile(path.toStdString());
    setProject(std::move(project), QFileInfo(path).absoluteFilePath());
}

void Document::setProject(Project project, const QString& filePath) {
    project.validate();
    // Build everything first: a pattern that cannot be built must not replace the open one.
    auto builder = std::make_unique<SegmentBuilder>(makeBuilder(project, project.editSampling));
    const int last = static_cast<int>(project.keyFrames.size()) - 1;
    auto current = std::make_unique<FrameEvaluation>(evaluateKeyFrame(*builder, project, last));
    m_project = std::move(project);
    m_filePath = filePath;
    m_builder = std::move(builder);
    m_current = std::move(current);
    // The final state first: it is what the user recognises.
    m_currentKeyFrame = last;
    emit projectReplaced();
    emit currentKeyFrameChanged(m_currentKeyFrame);
}

void Document::setCurrentKeyFrame(int index) {
    if (index < 0 || index >= keyFrameCount() || index == m_currentKeyFrame) {
        return;
    }
    m_currentKeyFrame = index;
    rebuildCurrent();
    emit currentKeyFrameChanged(index);
}

const FrameEvaluation& Document::currentEvaluation() const {
    ROTAFOLD_ASSERT(m_current != nullptr, "no project is open");
    return *m_current;
}

const SegmentBuilder& Document::editBuilder() const {
    ROTAFOLD_ASSERT(m_builder != nullptr, "no project is open");
    return *m_builder;
}

void Document::rebuildCurrent() {
    m_current = std::make_unique<FrameEvaluation>(
        evaluateKeyFrame(*m_builder, m_project, m_currentKeyFrame));
}

}  // namespace rotafold::model
