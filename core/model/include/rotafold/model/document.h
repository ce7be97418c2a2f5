#pragma once
// The open project as the GUI sees it: a QObject that owns the project, knows its file, and
// tells observers what changed. Links QtCore only; widgets observe it and never own the data.

#include <QObject>
#include <QString>
#include <memory>

#include "rotafold/evaluation.h"
#include "rotafold/project.h"

namespace rotafold::model {

class Document : public QObject {
    Q_OBJECT

public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    const Project& project() const { return m_project; }
    const QString& filePath() const { return m_filePath; }
    // The file name for titles ("untitled" when the project was never saved).
    QString displayName() const;

    // Reads a project file. Throws rotafold::Error (FileFormatError, GeometryError) and leaves the
    // current project untouched when the file cannot be used.
    void open(const QString& path);
    // Replaces the project (validated first; throws InvalidInputError and changes nothing).
    void setProject(Project project, const QString& filePath);

    int keyFrameCount() const { return static_cast<int>(m_project.keyFrames.size()); }
    int currentKeyFrame() const { return m_currentKeyFrame; }
    void setCurrentKeyFrame(int index);

    // The current key frame built and measured at the editing sampling.
    const FrameEvaluation& currentEvaluation() const;
    const SegmentBuilder& editBuilder() const;

signals:
    // The whole project was replaced (opened or set).
    void projectReplaced();
    void currentKeyFrameChanged(int index);

private:
    void rebuildCurrent();

    Project m_project;
    QString m_filePath;
    int m_currentKeyFrame = 0;
    std::unique_ptr<SegmentBuilder> m_builder;
    std::unique_ptr<FrameEvaluation> m_current;
};

}  // namespace rotafold::model
