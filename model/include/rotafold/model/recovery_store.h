#pragma once
// Where unsaved work survives a crash: one recovery file per open document in the recovery folder
// (the project as a .rfold, and a sidecar .json naming the file it belongs to, when it was
// written and by which process). A clean exit removes it; a Rotafold that starts after a crash
// finds the files whose process is gone and offers them back. QtCore only.

#include <QDateTime>
#include <QString>
#include <vector>

#include "rotafold/project.h"

namespace rotafold::model {

// A recovery file left by a Rotafold that did not exit cleanly.
struct RecoveryFile {
    QString recoveryPath;  // the autosaved project
    QString originalPath;  // the file it was autosaved for; empty for an untitled project
    QDateTime savedAt;
};

class RecoveryStore {
public:
    // `owner` tells apart the untitled documents of one process (the document's address).
    RecoveryStore(QString directory, quintptr owner);

    const QString& directory() const { return m_directory; }
    // The recovery file of the document saved at `projectPath` (empty: untitled): the path
    // hashed, or the process and owner for an untitled one.
    QString filePath(const QString& projectPath) const;
    // Writes the project and its sidecar (atomically). Throws rotafold::Error with a message.
    void save(const Project& project, const QString& projectPath) const;
    // Removes the document's recovery file and sidecar, if there are any.
    void remove(const QString& projectPath) const;
    void setDirectory(const QString& directory) { m_directory = directory; }

    // Recovery files of sessions that ended without a clean exit: their process is gone (a live
    // process, another window or instance, is still working on its file).
    static std::vector<RecoveryFile> find(const QString& directory);
    static void discard(const RecoveryFile& recovery);

private:
    QString m_directory;
    quintptr m_owner;
};

}  // namespace rotafold::model
