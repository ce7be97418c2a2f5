#include "rotafold/model/document.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QStandardPaths>
#include <cmath>
#include <optional>

#include "commands/key_frame_commands.h"
#include "commands/motion_commands.h"
#include "commands/pattern_commands.h"
#include "commands/undo_macro.h"
#include "rotafold/error.h"
#include "rotafold/fold_format.h"
#include "rotafold/project_file.h"

namespace rotafold::model {

namespace {

using Change = DocumentEditor::Change;

// Human numbering in command texts: control points from 1 (at the apex), frames as on the
// timeline (0 is the first).
QString pointText(int point) {
    return QString::number(point + 1);
}

void checkIndex(int index, int count, const char* what) {
    if (index < 0 || index >= count) {
        throw InvalidInputError(std::string("there is no ") + what + " " + std::to_string(index) +
                                " (there are " + std::to_string(count) + ")");
    }
}

}  // namespace

Document::Document(QObject* parent)
    : QObject(parent),
      m_scheduler([this]() -> std::optional<MotionScheduler::Job> {
          if (m_project.keyFrames.empty()) {
              return std::nullopt;
          }
          return MotionScheduler::Job{m_project, editOptions()};
      }),
      m_recovery(
          QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + "/recovery",
          reinterpret_cast<quintptr>(this)) {
    connect(&m_scheduler, &MotionScheduler::progress, this, &Document::motionEvaluationProgress);
    connect(&m_scheduler, &MotionScheduler::ready, this, &Document::motionEvaluationReady);
    connect(&m_undoStack, &QUndoStack::cleanChanged, this,
            [this](bool clean) { emit modifiedChanged(!clean); });
    connect(&m_autosaveTimer, &QTimer::timeout, this, &Document::autosaveNow);
    m_frameWorker = std::make_unique<FrameWorker>(
        [this](FrameWorker::Outcome outcome) { frameEvaluated(std::move(outcome)); });
}

Document::~Document() {
    m_frameWorker.reset();  // before the members its deliveries use
    m_scheduler.cancel();
    // A clean exit leaves no recovery file behind (unsaved changes were the user's choice).
    removeRecoveryFile();
}

QString Document::displayName() const {
    return m_filePath.isEmpty() ? tr("untitled") : QFileInfo(m_filePath).fileName();
}

// ---- Files ------------------------------------------------------------------------------------

void Document::open(const QString& path) {
    if (QFileInfo(path).suffix().compare("fold", Qt::CaseInsensitive) == 0) {
        // A FOLD export: its project comes back untitled, so that saving asks for a project
        // file instead of overwriting the FOLD file with another format.
        setProject(readFoldFile(path.toStdString()), QString());
        return;
    }
    Project project = readProjectFile(path.toStdString());
    setProject(std::move(project), QFileInfo(path).absoluteFilePath());
}

std::unique_ptr<SegmentBuilder> Document::checkedBuilder(const Project& candidate) const {
    candidate.validate();
    return std::make_unique<SegmentBuilder>(makeBuilder(candidate, candidate.editSampling));
}

void Document::setProject(Project project, const QString& filePath) {
    // Build first: a pattern that cannot be built must not replace the open one.
    auto builder = checkedBuilder(project);
    m_scheduler.cancel();
    removeRecoveryFile();
    m_project = std::move(project);
    m_builder = std::move(builder);
    m_undoStack.clear();
    m_undoStack.setClean();
    const bool pathChanged = m_filePath != filePath;
    m_filePath = filePath;
    // The final state first: it is what the user recognises.
    m_currentFrame = m_project.keyFrames.back().frame;
    m_current.reset();
    m_latest.reset();
    m_currentEvaluator.clear();
    m_scheduler.replaced();
    m_autosavedRevision = m_scheduler.revision();
    if (pathChanged) {
        emit filePathChanged(m_filePath);
    }
    emit projectReplaced();
    emit currentFrameChanged(m_currentFrame);
}

void Document::save() {
    if (m_filePath.isEmpty()) {
        throw Error("the project has no file yet; use Save As");
    }
    writeProjectFile(m_filePath.toStdString(), m_project);
    m_undoStack.setClean();
    removeRecoveryFile();
    m_autosavedRevision = m_scheduler.revision();
}

void Document::saveAs(const QString& path) {
    const QString absolute = QFileInfo(path).absoluteFilePath();
    writeProjectFile(absolute.toStdString(), m_project);
    removeRecoveryFile();  // named after the old path
    m_filePath = absolute;
    m_undoStack.setClean();
    m_autosavedRevision = m_scheduler.revision();
    emit filePathChanged(m_filePath);
}

// ---- Autosave and recovery --------------------------------------------------------------------

void Document::setAutosaveInterval(int seconds) {
    m_autosaveSeconds = std::max(0, seconds);
    if (m_autosaveSeconds > 0) {
        m_autosaveTimer.start(m_autosaveSeconds * 1000);
    } else {
        m_autosaveTimer.stop();
    }
}

void Document::setRecoveryDirectory(const QString& directory) {
    removeRecoveryFile();
    m_recovery.setDirectory(directory);
}

QString Document::recoveryFilePath() const {
    return m_recovery.filePath(m_filePath);
}

void Document::autosaveNow() {
    if (!isModified() || m_autosavedRevision == m_scheduler.revision() ||
        m_project.keyFrames.empty()) {
        return;
    }
    try {
        m_recovery.save(m_project, m_filePath);
        m_autosavedRevision = m_scheduler.revision();
    } catch (const std::exception& error) {
        emit autosaveFailed(tr("Autosave failed: %1").arg(QString::fromUtf8(error.what())));
    }
}

void Document::removeRecoveryFile() {
    m_recovery.remove(m_filePath);
}

void Document::restore(const RecoveryFile& recovery) {
    Project project = readProjectFile(recovery.recoveryPath.toStdString());
    setProject(std::move(project), recovery.originalPath);
    // Recovered work is unsaved work: mark it modified until the user saves.
    m_undoStack.resetClean();
    discardRecoveryFile(recovery);
}

// ---- Frames and evaluation --------------------------------------------------------------------

void Document::setCurrentFrame(int frame) {
    if (frame < 0 || frame >= frameCount() || frame == m_currentFrame) {
        return;
    }
    m_currentFrame = frame;
    m_current.reset();
    m_latest.reset();  // another frame's: never shown for this one
    emit currentFrameChanged(frame);
}

void Document::setCurrentKeyFrame(int index) {
    if (index >= 0 && index < keyFrameCount()) {
        setCurrentFrame(m_project.keyFrames[index].frame);
    }
}

MotionEvaluationOptions Document::editOptions() const {
    MotionEvaluationOptions options;
    options.sampling = m_project.editSampling;  // collisions: at the project's paper thickness
    return options;
}

const FrameResult& Document::currentFrameResult() const {
    ROTAFOLD_ASSERT(!m_project.keyFrames.empty(), "no project is open");
    auto& self = const_cast<Document&>(*this);
    if (!m_current && m_frameWorker->busyWith(m_scheduler.revision(), m_currentFrame)) {
        // The worker has this frame: wait for it rather than evaluate it twice.
        self.m_waitingForWorker = true;
        m_frameWorker->waitUntilIdle();
        self.m_waitingForWorker = false;
    }
    if (!m_current) {
        // Evaluated when asked for: a burst of edits (a drag, a script) costs one evaluation.
        self.evaluateCurrent();
    }
    return *m_current;
}

const FrameResult& Document::shownFrameResult() const {
    if (m_current || !inGesture() || !m_latest) {
        return currentFrameResult();
    }
    requestCurrentFrame();
    m_viewsBehind = true;
    return *m_latest;
}

bool Document::shownFrameResultCurrent() const {
    return m_current || !inGesture() || !m_latest;
}

const FrameResult* Document::currentFrameResultIfReady() const {
    const FrameResult& shown = shownFrameResult();  // asks the worker when it is behind
    return shownFrameResultCurrent() ? &shown : nullptr;
}

void Document::requestCurrentFrame() const {
    const quint64 revision = m_scheduler.revision();
    if (m_frameWorker->busyWith(revision, m_currentFrame)) {
        return;
    }
    FrameWorker::Request request;
    request.project = m_project;
    request.options = editOptions();
    request.builder = std::make_unique<SegmentBuilder>(editBuilder());
    request.frame = m_currentFrame;
    request.revision = revision;
    m_frameWorker->request(std::move(request));
}

void Document::frameEvaluated(FrameWorker::Outcome outcome) {
    if (outcome.revision != m_scheduler.revision() || outcome.frame != m_currentFrame ||
        m_project.keyFrames.empty()) {
        return;  // an edit or another frame came after it
    }
    if (outcome.result) {
        m_current = std::move(outcome.result);
        m_latest = m_current;
    } else {
        // The views ask again, and the frame is evaluated here: its error reaches them as it
        // would have without the worker.
        m_latest.reset();
    }
    if (!m_viewsBehind) {
        return;
    }
    if (m_waitingForWorker) {
        // Delivered inside a view's currentFrameResult(): the others refresh after it.
        QMetaObject::invokeMethod(
            this, [this] { emitCurrentFrameEvaluated(); }, Qt::QueuedConnection);
    } else {
        emitCurrentFrameEvaluated();
    }
}

void Document::emitCurrentFrameEvaluated() {
    if (!m_viewsBehind || m_project.keyFrames.empty()) {
        return;
    }
    m_viewsBehind = false;
    emit currentFrameEvaluated();
}

void Document::waitForCurrentFrame() {
    m_frameWorker->waitUntilIdle();
    if (m_viewsBehind && !shownFrameResultCurrent()) {
        currentFrameResult();  // the worker's result was superseded or failed: here, then
    }
    emitCurrentFrameEvaluated();
}

void Document::evaluateCurrent() {
    // The background results serve when they are current; otherwise this frame alone.
    if (motionEvaluationCurrent() && m_currentFrame < static_cast<int>(motionFrames().size())) {
        m_current = std::make_shared<const FrameResult>(motionFrames()[m_currentFrame]);
        m_latest = m_current;
        return;
    }
    MotionEvaluationOptions options = editOptions();
    options.onlyFrames = {m_currentFrame};
    options.threads = 1;
    options.builder = &editBuilder();
    m_currentEvaluator.evaluate(m_project, options);
    m_current = std::make_shared<const FrameResult>(m_currentEvaluator.frames()[m_currentFrame]);
    m_latest = m_current;
}

const SegmentBuilder& Document::editBuilder() const {
    ROTAFOLD_ASSERT(!m_project.keyFrames.empty(), "no project is open");
    if (!m_builder) {
        // Cannot fail: every pattern edit was checked on a copy before its command was pushed.
        m_builder =
            std::make_unique<SegmentBuilder>(makeBuilder(m_project, m_project.editSampling));
    }
    return *m_builder;
}

void Document::setBackgroundEvaluation(bool enabled) {
    m_scheduler.setEnabled(enabled);
}

void Document::cancelMotionEvaluation() {
    m_scheduler.cancel();
}

bool Document::waitForMotionEvaluation(int timeoutMilliseconds) {
    return m_scheduler.waitUntilCurrent(timeoutMilliseconds);
}

// ---- Edits ------------------------------------------------------------------------------------

void Document::beginGesture() {
    m_gesture = m_nextGesture++;
    m_scheduler.setHeld(true);
}

void Document::endGesture() {
    m_gesture = 0;
    m_gestureMacro.reset();  // the key frame the gesture made and its edits: one undo step
    m_scheduler.setHeld(false);
    if (m_viewsBehind && !m_project.keyFrames.empty()) {
        currentFrameResult();  // the drag's last frame, up to date, before the views are told
        emitCurrentFrameEvaluated();
    }
}

int Document::editableKeyFrame() {
    const int current = currentKeyFrame();
    if (current >= 0) {
        return current;
    }
    const int frame = m_currentFrame;
    if (m_gesture == 0) {
        return addFrameAsKeyFrame(frame);
    }
    if (!m_gestureMacro) {
        m_gestureMacro = std::make_unique<UndoMacro>(
            m_undoStack, tr("Edit frame %1 (made a key frame)").arg(frame));
    }
    try {
        return addFrameAsKeyFrame(frame);
    } catch (...) {
        m_gestureMacro.reset();  // nothing was pushed: the empty macro closes
        throw;
    }
}

void Document::changed(Change change, int keyIndex) {
    m_scheduler.changed();  // a new revision first: the old results no longer count
    m_current.reset();
    if (change == Change::Pattern) {
        // The builder the edit was checked with, when it is the new pattern's; otherwise rebuilt
        // when next needed (undoing a burst of edits builds once).
        m_builder.reset();
        if (m_checkedBuilder &&
            m_checkedBuilder->builtFor(m_project.pattern, m_project.editSampling)) {
            m_builder = std::move(m_checkedBuilder);
        }
        m_checkedBuilder.reset();
    }
    if (m_currentFrame >= frameCount()) {
        m_currentFrame = frameCount() - 1;
        m_latest.reset();
        emit currentFrameChanged(m_currentFrame);
    }
    if (inGesture() && m_latest) {
        // A drag's frame: on the worker from now, while the GUI thread handles the signals.
        requestCurrentFrame();
    }
    switch (change) {
        case Change::Pattern:
            emit patternChanged();
            break;
        case Change::Motion:
            emit motionSettingsChanged();
            break;
        case Change::KeyFrameAdded:
            emit keyFrameAdded(keyIndex);
            break;
        case Change::KeyFrameRemoved:
            emit keyFrameRemoved(keyIndex);
            break;
        case Change::KeyFrame:
            emit keyFrameChanged(keyIndex);
            break;
    }
}

void Document::push(std::unique_ptr<QUndoCommand> command) {
    m_undoStack.push(command.release());
}

template <class Command>
void Document::pushEdit(std::unique_ptr<Command> command,
                        const std::function<void(const Project&)>& check) {
    Project candidate = m_project;
    auto& slot = command->valueIn(candidate);
    if (slot == command->newValue()) {
        return;
    }
    slot = command->newValue();
    check(candidate);
    push(std::move(command));
}

template <class Command>
void Document::pushPatternEdit(std::unique_ptr<Command> command) {
    Project candidate = m_project;
    auto& slot = command->valueIn(candidate);
    if (slot == command->newValue()) {
        return;
    }
    slot = command->newValue();
    m_checkedBuilder = checkedBuilder(candidate);
    const std::vector<std::pair<int, KeyFrame>> designs = refittedDesigns(candidate);
    if (designs.empty()) {
        push(std::move(command));
        return;
    }
    // The pattern and the folds that keep the designs' rulings: one undo step (the gesture's
    // while a drag lasts).
    std::optional<UndoMacro> macro;
    if (m_gesture == 0) {
        macro.emplace(m_undoStack, command->text());
    } else if (!m_gestureMacro) {
        m_gestureMacro = std::make_unique<UndoMacro>(m_undoStack, command->text());
    }
    push(std::move(command));
    for (const auto& [index, key] : designs) {
        push(std::make_unique<KeyFrameDesignCommand>(
            *this, index, key, m_gesture, tr("Keep the rulings of key frame %1").arg(key.frame)));
    }
}

namespace {

void checkMotion(const Project& project) {
    project.validateMotion();
}

void checkNothing(const Project&) {}

void checkPoint(const Document& document, int keyIndex, int point,
                std::vector<double> FoldParameters::*profile, const char* pointName) {
    checkIndex(keyIndex, document.keyFrameCount(), "key frame");
    checkIndex(point,
               static_cast<int>((document.project().keyFrames[keyIndex].fold.*profile).size()),
               pointName);
}

}  // namespace

void Document::setFoldAngle(int keyIndex, int point, double radians) {
    checkPoint(*this, keyIndex, point, &FoldParameters::foldAngle, "fold-angle control point");
    FoldParameters fold = m_project.keyFrames[keyIndex].fold;
    fold.foldAngle[point] = radians;
    if (pushFoldKeepingDesign(keyIndex, fold,
                              tr("Change fold angle at point %1 of key frame %2")
                                  .arg(pointText(point))
                                  .arg(m_project.keyFrames[keyIndex].frame))) {
        return;
    }
    pushEdit(std::make_unique<FoldAngleCommand>(*this, keyIndex, point, radians, m_gesture,
                                                tr("Change fold angle at point %1 of key frame %2")
                                                    .arg(pointText(point))
                                                    .arg(m_project.keyFrames[keyIndex].frame)),
             checkMotion);
}

void Document::setTorsion(int keyIndex, int point, double perMillimetre) {
    checkPoint(*this, keyIndex, point, &FoldParameters::torsion, "torsion control point");
    FoldParameters fold = m_project.keyFrames[keyIndex].fold;
    fold.torsion[point] = perMillimetre;
    if (pushFoldKeepingDesign(keyIndex, fold,
                              tr("Change torsion at point %1 of key frame %2")
                                  .arg(pointText(point))
                                  .arg(m_project.keyFrames[keyIndex].frame))) {
        return;
    }
    pushEdit(std::make_unique<TorsionCommand>(*this, keyIndex, point, perMillimetre, m_gesture,
                                              tr("Change torsion at point %1 of key frame %2")
                                                  .arg(pointText(point))
                                                  .arg(m_project.keyFrames[keyIndex].frame)),
             checkMotion);
}

void Document::setPose(int keyIndex, const SegmentPose& pose) {
    checkIndex(keyIndex, keyFrameCount(), "key frame");
    SegmentPose normalised = pose;
    normalised.rotation.normalize();
    pushEdit(std::make_unique<PoseCommand>(
                 *this, keyIndex, normalised, m_gesture,
                 tr("Move the segment of key frame %1").arg(m_project.keyFrames[keyIndex].frame)),
             checkMotion);
}

void Document::setSegmentCount(int segments) {
    pushPatternEdit(std::make_unique<SegmentCountCommand>(
        *this, segments, m_gesture, tr("Change the number of segments to %1").arg(segments)));
}

void Document::setBoundaryCurvature(double perMillimetre) {
    pushPatternEdit(std::make_unique<BoundaryCurvatureCommand>(
        *this, perMillimetre, m_gesture, tr("Change the boundary crease curvature")));
}

void Document::setCreaseCurvature(int point, double perMillimetre) {
    checkIndex(point, static_cast<int>(m_project.pattern.creaseCurvature.size()),
               "crease control point");
    pushPatternEdit(std::make_unique<CreaseCurvatureCommand>(
        *this, point, perMillimetre, m_gesture,
        tr("Change crease curvature at point %1").arg(pointText(point))));
}

void Document::setInterpolation(Interpolation interpolation) {
    pushEdit(std::make_unique<InterpolationCommand>(*this, interpolation,
                                                    interpolation == Interpolation::Linear
                                                        ? tr("Interpolate linearly")
                                                        : tr("Interpolate with monotone cubics")),
             checkNothing);
}

void Document::setOptimisePoseEveryFrame(bool enabled) {
    pushEdit(std::make_unique<OptimisePoseEveryFrameCommand>(
                 *this, enabled,
                 enabled ? tr("Optimise the pose in every frame")
                         : tr("Interpolate the pose between keys")),
             checkNothing);
}

void Document::setPaperThickness(double thickness) {
    pushEdit(std::make_unique<PaperThicknessCommand>(
                 *this, thickness, tr("Set the paper thickness to %1 mm").arg(thickness)),
             checkMotion);
}

void Document::setEditCreaseSamples(int samples) {
    pushEdit(std::make_unique<EditSamplingCommand>(*this, samples,
                                                   tr("Edit at %1 crease samples").arg(samples)),
             [](const Project& p) { p.editSampling.validate(); });
}

PoseOptimization Document::optimisePose(int keyIndex) {
    checkIndex(keyIndex, keyFrameCount(), "key frame");
    PoseOptimizerOptions options = reproduciblePoseOptions();
    options.gapSamples = m_project.editSampling.gapSamples;
    PoseOptimizer optimizer(options);
    const SegmentShape shape = buildKeyFrame(editBuilder(), m_project, keyIndex);
    const PoseOptimization result =
        optimizer.optimize(shape, editBuilder().pattern(), m_project.keyFrames[keyIndex].pose);
    // A change that does not close the gap is not worth an undo step.
    constexpr double kImprovement = 1e-9;  // [mm]
    if (!(result.pose == m_project.keyFrames[keyIndex].pose) &&
        result.gapAfter < result.gapBefore - kImprovement) {
        const QString text = tr("Optimise the pose of key frame %1 (gap %2 → %3 mm)")
                                 .arg(m_project.keyFrames[keyIndex].frame)
                                 .arg(result.gapBefore, 0, 'f', 3)
                                 .arg(result.gapAfter, 0, 'f', 3);
        const UndoMacro macro(m_undoStack, text);
        setPose(keyIndex, result.pose);
    }
    return result;
}

void Document::applyOptimisedPoses(const std::vector<std::optional<PoseOptimization>>& poses) {
    if (static_cast<int>(poses.size()) != keyFrameCount()) {
        throw InvalidInputError("the optimised poses are for " + std::to_string(poses.size()) +
                                " key frames, the motion has " + std::to_string(keyFrameCount()) +
                                "; optimise again");
    }
    bool changes = !m_project.motion.optimisePoseEveryFrame;
    for (int k = 0; k < keyFrameCount(); ++k) {
        changes = changes || (poses[k] && !(poses[k]->pose == m_project.keyFrames[k].pose));
    }
    if (!changes) {
        return;  // an empty undo step would only confuse
    }
    const UndoMacro macro(m_undoStack, tr("Optimise the pose in all frames"));
    for (int k = 0; k < keyFrameCount(); ++k) {
        if (poses[k]) {
            setPose(k, poses[k]->pose);
        }
    }
    setOptimisePoseEveryFrame(true);
}

void Document::setFrameCount(int frames) {
    pushEdit(std::make_unique<FrameCountCommand>(*this, frames, m_gesture,
                                                 tr("Change the motion to %1 frames").arg(frames)),
             checkMotion);
}

void Document::moveKeyFrame(int keyIndex, int frame) {
    checkIndex(keyIndex, keyFrameCount(), "key frame");
    pushEdit(std::make_unique<MoveKeyFrameCommand>(*this, keyIndex, frame, m_gesture,
                                                   tr("Move key frame %1 to frame %2")
                                                       .arg(m_project.keyFrames[keyIndex].frame)
                                                       .arg(frame)),
             checkMotion);
}

void Document::renameKeyFrame(int keyIndex, const QString& name) {
    checkIndex(keyIndex, keyFrameCount(), "key frame");
    pushEdit(
        std::make_unique<RenameKeyFrameCommand>(
            *this, keyIndex, name.toStdString(),
            tr("Rename key frame %1 to “%2”").arg(m_project.keyFrames[keyIndex].frame).arg(name)),
        checkNothing);
}

void Document::addKeyFrame(const KeyFrame& key) {
    if (m_project.keyFrameAt(key.frame) >= 0) {
        throw InvalidInputError("frame " + std::to_string(key.frame) + " is a key frame already");
    }
    Project candidate = m_project;
    const int index = candidate.keyFrameInsertionIndex(key.frame);
    candidate.keyFrames.insert(candidate.keyFrames.begin() + index, key);
    candidate.validateMotion();
    push(std::make_unique<AddKeyFrameCommand>(*this, index, key,
                                              tr("Add key frame %1").arg(key.frame)));
}

void Document::removeKeyFrame(int keyIndex) {
    checkIndex(keyIndex, keyFrameCount(), "key frame");
    if (keyFrameCount() == 1) {
        throw InvalidInputError("the last key frame cannot be removed: a motion needs one");
    }
    push(std::make_unique<RemoveKeyFrameCommand>(
        *this, keyIndex, m_project.keyFrames[keyIndex],
        tr("Remove key frame %1").arg(m_project.keyFrames[keyIndex].frame)));
}

void Document::setKeyFrameShape(int keyIndex, const FoldParameters& fold) {
    checkIndex(keyIndex, keyFrameCount(), "key frame");
    fold.validate();
    if (fold.foldAngle.size() == m_project.keyFrames[keyIndex].fold.foldAngle.size() &&
        pushFoldKeepingDesign(
            keyIndex, fold,
            tr("Change the shape of key frame %1").arg(m_project.keyFrames[keyIndex].frame))) {
        return;
    }
    pushEdit(std::make_unique<KeyFrameShapeCommand>(
                 *this, keyIndex, fold, m_gesture,
                 tr("Change the shape of key frame %1").arg(m_project.keyFrames[keyIndex].frame)),
             [this, keyIndex](const Project& p) {
                 p.validateMotion();
                 buildKeyFrame(editBuilder(), p, keyIndex);
             });
}

bool Document::applyOptimisedShape(int frame, const ShapeOptimization& result) {
    checkIndex(frame, frameCount(), "frame");
    constexpr double kImprovement = 1e-9;  // [mm]
    if (!(result.gapAfter < result.gapBefore - kImprovement)) {
        return false;  // an undo step that changes nothing useful would only confuse
    }
    const QString text = tr("Optimise the shape of frame %1 (gap %2 → %3 mm)")
                             .arg(frame)
                             .arg(result.gapBefore, 0, 'f', 3)
                             .arg(result.gapAfter, 0, 'f', 3);
    const int key = m_project.keyFrameAt(frame);
    if (key < 0) {
        KeyFrame added;
        added.name = "frame " + std::to_string(frame);
        added.frame = frame;
        added.fold = result.fold;
        added.pose = result.pose;
        added.pose.rotation.normalize();
        Project candidate = m_project;
        const int index = candidate.keyFrameInsertionIndex(frame);
        candidate.keyFrames.insert(candidate.keyFrames.begin() + index, added);
        candidate.validateMotion();
        buildKeyFrame(editBuilder(), candidate, index);
        push(std::make_unique<AddKeyFrameCommand>(*this, index, added, text));
        return true;
    }
    // Checked whole before anything is pushed, so that the step is never half done.
    Project candidate = m_project;
    candidate.keyFrames[key].fold = result.fold;
    candidate.keyFrames[key].pose = result.pose;
    candidate.keyFrames[key].pose.rotation.normalize();
    result.fold.validate();
    candidate.validateMotion();
    buildKeyFrame(editBuilder(), candidate, key);
    const UndoMacro macro(m_undoStack, text);
    setKeyFrameShape(key, result.fold);
    setPose(key, result.pose);
    return true;
}

bool Document::applyGeneratedMotion(const Project& generated, const QString& text) {
    if (generated.pattern != m_project.pattern ||
        generated.motion.frameCount != m_project.motion.frameCount) {
        throw InvalidInputError(
            "the generated motion belongs to another crease pattern or frame count: generate it "
            "again");
    }
    if (generated.keyFrames.empty()) {
        throw InvalidInputError("the generated motion has no key frames");
    }
    generated.validateMotion();
    if (generated.keyFrames == m_project.keyFrames && m_project.motion.optimisePoseEveryFrame) {
        return false;
    }
    if (generated.keyFrames.size() < 2 ||
        generated.keyFrames.front().frame != m_project.keyFrames.front().frame ||
        generated.keyFrames.back().frame != m_project.keyFrames.back().frame) {
        throw InvalidInputError(
            "a generated motion starts and ends where the motion does (its first and last key "
            "frames): generate it again");
    }
    // Built from the existing commands, so that every view hears of each change and one undo
    // restores the motion exactly: the inner keys go, the first and the last change in place,
    // the generated inner keys come in.
    // Never half a motion: an exception undoes what was pushed.
    const UndoMacro macro(m_undoStack, text, UndoMacro::OnException::Undo);
    setOptimisePoseEveryFrame(true);
    while (keyFrameCount() > 2) {
        removeKeyFrame(1);
    }
    for (int end : {0, 1}) {
        const KeyFrame& key = end == 0 ? generated.keyFrames.front() : generated.keyFrames.back();
        setKeyFrameShape(end, key.fold);
        setPose(end, key.pose);
        renameKeyFrame(end, QString::fromStdString(key.name));
    }
    for (std::size_t k = 1; k + 1 < generated.keyFrames.size(); ++k) {
        addKeyFrame(generated.keyFrames[k]);
    }
    return true;
}

bool Document::applyRepairedDesign(const Project& repaired, const QString& text) {
    if (repaired.motion.frameCount != m_project.motion.frameCount) {
        throw InvalidInputError("the repaired design has another frame count: repair it again");
    }
    if (repaired.keyFrames.size() < 2 ||
        repaired.keyFrames.front().frame != m_project.keyFrames.front().frame ||
        repaired.keyFrames.back().frame != m_project.keyFrames.back().frame) {
        throw InvalidInputError(
            "a repaired design starts and ends where the motion does (its first and last key "
            "frames): repair it again");
    }
    if (repaired.pattern == m_project.pattern && repaired.keyFrames == m_project.keyFrames) {
        return false;
    }
    // The end state is checked whole (it must build at the editing sampling); the steps in
    // between need not be a design of their own.
    Project candidate = m_project;
    candidate.pattern = repaired.pattern;
    candidate.keyFrames = repaired.keyFrames;
    candidate.validate();
    std::unique_ptr<SegmentBuilder> builder = checkedBuilder(candidate);
    for (int k = 0; k < static_cast<int>(candidate.keyFrames.size()); ++k) {
        buildKeyFrame(*builder, candidate, k);
    }
    const UndoMacro macro(m_undoStack, text, UndoMacro::OnException::Undo);
    while (keyFrameCount() > 2) {
        removeKeyFrame(1);
    }
    if (repaired.pattern != m_project.pattern) {
        m_checkedBuilder = std::move(builder);  // the new pattern's, for its first frame
        push(std::make_unique<PatternCommand>(*this, repaired.pattern, text));
    }
    for (int index : {0, 1}) {
        const KeyFrame& key = index == 0 ? repaired.keyFrames.front() : repaired.keyFrames.back();
        if (!(m_project.keyFrames[index] == key)) {
            push(std::make_unique<KeyFrameDesignCommand>(*this, index, key, 0, text));
        }
    }
    for (std::size_t k = 1; k + 1 < repaired.keyFrames.size(); ++k) {
        addKeyFrame(repaired.keyFrames[k]);
    }
    return true;
}

int Document::addFrameAsKeyFrame(int frame) {
    const KeyFrame key = keyFrameFromFrame(m_project, frame, m_project.editSampling);
    Project candidate = m_project;
    const int index = candidate.keyFrameInsertionIndex(frame);
    candidate.keyFrames.insert(candidate.keyFrames.begin() + index, key);
    candidate.validateMotion();
    push(std::make_unique<AddKeyFrameCommand>(*this, index, key,
                                              tr("Add frame %1 as key frame").arg(frame)));
    return index;
}

}  // namespace rotafold::model
