#include "rotafold/model/recovery_store.h"

#include <signal.h>

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>

#include "rotafold/atomic_file.h"
#include "rotafold/error.h"
#include "rotafold/project_file.h"

namespace rotafold::model {

namespace {

QString sidecarPath(const QString& recoveryPath) {
    return recoveryPath + ".json";
}

// Whether the process that wrote a sidecar still runs (POSIX: signal 0 checks without sending).
bool processIsAlive(qint64 pid) {
    return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == 0;
}

}  // namespace

RecoveryStore::RecoveryStore(QString directory, quintptr owner)
    : m_directory(std::move(directory)), m_owner(owner) {}

QString RecoveryStore::filePath(const QString& projectPath) const {
    const QString key = projectPath.isEmpty() ? QStringLiteral("untitled-%1-%2")
                                                    .arg(QCoreApplication::applicationPid())
                                                    .arg(m_owner, 0, 16)
                                              : projectPath;
    const QString hash = QString::fromLatin1(
        QCryptographicHash::hash(key.toUtf8(), QCryptographicHash::Sha1).toHex().left(16));
    return m_directory + "/" + hash + ".rfold";
}

void RecoveryStore::save(const Project& project, const QString& projectPath) const {
    if (!QDir().mkpath(m_directory)) {
        throw Error("cannot create the recovery folder '" + m_directory.toStdString() + "'");
    }
    const QString path = filePath(projectPath);
    writeProjectFile(path.toStdString(), project);
    const QJsonObject sidecar{{"original_path", projectPath},
                              {"saved_at", QDateTime::currentDateTimeUtc().toString(Qt::ISODate)},
                              {"pid", QCoreApplication::applicationPid()}};
    writeFileAtomically(sidecarPath(path).toStdString(),
                        QJsonDocument(sidecar).toJson().toStdString());
}

void RecoveryStore::remove(const QString& projectPath) const {
    const QString path = filePath(projectPath);
    QFile::remove(path);
    QFile::remove(sidecarPath(path));
}

std::vector<RecoveryFile> RecoveryStore::find(const QString& directory) {
    std::vector<RecoveryFile> found;
    const QDir folder(directory);
    for (const QFileInfo& info : folder.entryInfoList({"*.rfold"}, QDir::Files, QDir::Time)) {
        QFile sidecar(sidecarPath(info.absoluteFilePath()));
        if (!sidecar.open(QIODevice::ReadOnly)) {
            continue;  // a save in progress, or not ours
        }
        const QJsonObject meta = QJsonDocument::fromJson(sidecar.read(1 << 16)).object();
        const auto pid = static_cast<qint64>(meta.value("pid").toDouble(-1));
        // This process's own files, and those of a live process, are not left by a crash.
        if (pid == QCoreApplication::applicationPid() || processIsAlive(pid)) {
            continue;
        }
        found.push_back({info.absoluteFilePath(), meta.value("original_path").toString(),
                         QDateTime::fromString(meta.value("saved_at").toString(), Qt::ISODate)});
    }
    return found;
}

void RecoveryStore::discard(const RecoveryFile& recovery) {
    QFile::remove(recovery.recoveryPath);
    QFile::remove(sidecarPath(recovery.recoveryPath));
}

}  // namespace rotafold::model
