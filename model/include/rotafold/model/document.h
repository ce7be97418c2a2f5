#pragma once
// The open project as the GUI sees it: a QObject that owns the project and its undo stack, knows
// its file, evaluates the motion in the background and tells observers what changed. Links QtCore
// and QtGui only; widgets observe it and push edits through its methods, never own the data.

#include <QDateTime>
#include <QObject>
#include <QString>
#include <QTimer>
#include <QUndoStack>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "rotafold/model/frame_worker.h"
#include "rotafold/model/motion_scheduler.h"
#include "rotafold/model/recovery_store.h"
#include "rotafold/motion.h"
#include "rotafold/project.h"
#include "rotafold/ruling_design.h"
#include "rotafold/shape_optimizer.h"

namespace rotafold::model {

class DocumentEditor;
class UndoMacro;

class Document : public QObject {
    Q_OBJECT

public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    const Project& project() const { return m_project; }
    QUndoStack* undoStack() { return &m_undoStack; }
    const QString& filePath() const { return m_filePath; }
    // The file name for titles ("untitled" when the project was never saved).
    QString displayName() const;
    // Unsaved changes (the undo stack is away from its clean state).
    bool isModified() const { return !m_undoStack.isClean(); }

    // ---- Files -------------------------------------------------------------------------------
    // Reads a project file (any supported version), or the project a FOLD file that Rotafold
    // exported carries (.fold: opened untitled, so that Save asks for a project file). Throws
    // rotafold::Error (FileFormatError, GeometryError) and leaves the current project untouched
    // when the file cannot be used.
    void open(const QString& path);
    // Replaces the project (validated first; throws InvalidInputError and changes nothing). The
    // undo history is cleared; the project counts as unmodified.
    void setProject(Project project, const QString& filePath);
    // Saves atomically (a failed save leaves the old file intact) and marks the document clean.
    // Throws rotafold::Error with a message for the user; the project stays modified then.
    void save();
    void saveAs(const QString& path);

    // ---- Autosave and recovery ---------------------------------------------------------------
    // Autosaves every `seconds` (0 switches it off) into the recovery folder while modified.
    void setAutosaveInterval(int seconds);
    int autosaveInterval() const { return m_autosaveSeconds; }
    void setRecoveryDirectory(const QString& directory);
    const QString& recoveryDirectory() const { return m_recovery.directory(); }
    // Writes the recovery file now (what the timer does). Errors are reported by
    // autosaveFailed(), never thrown: autosave must not interrupt the user.
    void autosaveNow();
    QString recoveryFilePath() const;
    // Recovery files of sessions that ended without a clean exit (RecoveryStore::find).
    static std::vector<RecoveryFile> findRecoveryFiles(const QString& directory) {
        return RecoveryStore::find(directory);
    }
    // Opens a recovery file as a modified project that saves to its original path.
    void restore(const RecoveryFile& recovery);
    static void discardRecoveryFile(const RecoveryFile& recovery) {
        RecoveryStore::discard(recovery);
    }

    // ---- Frames and evaluation ---------------------------------------------------------------
    int frameCount() const { return m_project.motion.frameCount; }
    int keyFrameCount() const { return static_cast<int>(m_project.keyFrames.size()); }
    int currentFrame() const { return m_currentFrame; }
    void setCurrentFrame(int frame);
    // The key frame at the current frame, or −1 when it is interpolated.
    int currentKeyFrame() const { return m_project.keyFrameAt(m_currentFrame); }
    void setCurrentKeyFrame(int index);  // jumps to that key frame's frame

    // The current frame built and measured at the editing sampling (always up to date: inside a
    // gesture it waits for the worker's evaluation of the latest edit).
    const FrameResult& currentFrameResult() const;
    const FrameEvaluation& currentEvaluation() const { return currentFrameResult().evaluation; }
    // For the views: the current frame as last evaluated. Inside a gesture (a drag) an edit's
    // frame is evaluated on a worker thread, not on the GUI thread: meanwhile this is the last
    // completed evaluation (shownFrameResultCurrent() false), and currentFrameEvaluated() tells
    // when the new one is in. Otherwise it is currentFrameResult(). A view shows nothing older.
    const FrameResult& shownFrameResult() const;
    bool shownFrameResultCurrent() const;
    // What a view refreshes with: the current frame's result when it is up to date, else null
    // (inside a gesture while the worker evaluates the latest edit): then the view keeps what it
    // shows, and currentFrameEvaluated() follows.
    const FrameResult* currentFrameResultIfReady() const;
    // Blocks until the worker's evaluation of the latest edit is in and currentFrameEvaluated()
    // has been emitted for it (benchmarks and tests: what the event loop does in the app).
    void waitForCurrentFrame();
    const SegmentBuilder& editBuilder() const;

    // Every frame at the editing sampling, from the last finished background evaluation; check
    // motionEvaluationCurrent() to know whether it reflects the latest edit.
    const std::vector<FrameResult>& motionFrames() const { return m_scheduler.frames(); }
    bool motionEvaluationCurrent() const { return m_scheduler.current(); }
    bool motionEvaluationRunning() const { return m_scheduler.running(); }
    // Evaluates the whole motion in the background after every change (on by default); during a
    // gesture (a drag) it waits for the gesture's end.
    void setBackgroundEvaluation(bool enabled);
    // Blocks (processing events) until the background evaluation is current, for tests and the
    // command line. Returns false on timeout.
    bool waitForMotionEvaluation(int timeoutMilliseconds = 30000);
    void cancelMotionEvaluation();

    // ---- Edits: each pushes one undoable command ---------------------------------------------
    // Edits validate first and throw InvalidInputError / GeometryError without changing anything.
    // While a Gesture lives (a mouse drag: held from the press to the release) repeated edits
    // of the same value merge into one command, and the background evaluation of the motion
    // waits for its end.
    class Gesture {
    public:
        explicit Gesture(Document& document) : m_document(document) { m_document.beginGesture(); }
        ~Gesture() { m_document.endGesture(); }
        Gesture(const Gesture&) = delete;
        Gesture& operator=(const Gesture&) = delete;

    private:
        Document& m_document;
    };
    bool inGesture() const { return m_gesture != 0; }
    // The key frame an edit at the current frame goes to: the current key frame, or the current
    // frame made a key frame first (Document::addFrameAsKeyFrame), as in the paper. Inside a
    // gesture the new key frame and the edits form one undo step.
    int editableKeyFrame();

    void setFoldAngle(int keyIndex, int point, double radians);
    void setTorsion(int keyIndex, int point, double perMillimetre);
    void setPose(int keyIndex, const SegmentPose& pose);
    void setSegmentCount(int segments);
    void setBoundaryCurvature(double perMillimetre);
    void setCreaseCurvature(int point, double perMillimetre);
    void setInterpolation(Interpolation interpolation);
    void setOptimisePoseEveryFrame(bool enabled);
    void setFrameCount(int frames);
    // The sheet's thickness: faces crossing by less count as touching, not colliding.
    void setPaperThickness(double millimetres);
    // The crease samples n of the editing sampling (the density of every interactive frame).
    void setEditCreaseSamples(int samples);
    // Optimises the pose of a key frame (MATH.md §5.5) and pushes it as one command; returns the
    // optimiser's report (gap before/after). Nothing is pushed when the gap does not improve.
    PoseOptimization optimisePose(int keyIndex);
    // Sets the poses of several key frames as one undo step (Motion ▸ Optimise Pose in All Frames:
    // also switches on the per-frame pose optimisation of the interpolated frames).
    void applyOptimisedPoses(const std::vector<std::optional<PoseOptimization>>& poses);
    // Every fold angle and torsion of a key frame at once (the profiles' lengths may change).
    void setKeyFrameShape(int keyIndex, const FoldParameters& fold);
    // Applies a shape optimisation of `frame` (Motion ▸ Optimise Shape of This Frame) as one
    // undo step: an interpolated frame becomes a key frame with the optimised shape and pose, a
    // key frame gets them. Returns false and pushes nothing when the gap did not improve.
    // Throws InvalidInputError when the result does not fit the project.
    bool applyOptimisedShape(int frame, const ShapeOptimization& result);
    // Replaces the motion's key frames by a generated motion's (Motion ▸ Generate Motion…) as one
    // undo step named `text`, and turns on the pose optimisation of every frame, which the
    // generated keys rely on. Returns false and pushes nothing when they are the same. Throws
    // InvalidInputError when `generated` has another pattern or frame count, or does not start
    // and end with key frames where the motion does.
    bool applyGeneratedMotion(const Project& generated, const QString& text);
    // Replaces the crease pattern and the key frames by a repaired design's (Motion ▸ Make It
    // Fold…: its pattern, its flat key and its closed final state) as one undo step named
    // `text`. Returns false and pushes nothing when they are the same. Throws InvalidInputError
    // (and changes nothing) when `repaired` is not a valid project, has another frame count, or
    // does not start and end with key frames where the motion does.
    bool applyRepairedDesign(const Project& repaired, const QString& text);
    // ---- Designing by rulings (MATH.md §1.9; document_rulings.cpp) ----------------------------
    // Designs key frame `keyIndex` by `design` (its fold angle at the crease start is the key
    // frame's): the fold is fitted to the rulings and the key frame keeps the design. Refused with
    // GeometryError naming the reason, and nothing changed, when the rulings need a fold of 180°
    // or more, cross inside the paper (at the editing sampling) where the key frame's present
    // ones do not, or the emphasised handle cannot be reached.
    RulingFit setKeyFrameRulings(int keyIndex, const RulingParameters& design,
                                 const std::optional<RulingHandle>& emphasised = {});
    // One ruling turned to `radians`: the key frame's design (or, in the fold form, the rulings
    // it shows at the project's ruling control points) with that handle changed. What a drag in
    // the crease editor and an edit of the ruling table do.
    RulingFit setRuling(int keyIndex, const RulingHandle& handle, double radians);
    // The key frame back in the fold form: its fold stays, its design is dropped.
    void clearKeyFrameRulings(int keyIndex);
    // The rulings key frame `keyIndex` shows at its ruling control points (its design's count, or
    // the project's), and its design when it has one.
    RulingParameters keyFrameRulings(int keyIndex) const;
    // The current frame's rulings: its key frame's (as keyFrameRulings), or the interpolated
    // frame's at the project's ruling control points.
    RulingParameters currentRulings() const;
    // The number of ruling control points (0: the default, 2M − 1); designs are resampled to it
    // and their folds fitted again, in the same undo step.
    void setRulingControlPoints(int count);

    void addKeyFrame(const KeyFrame& key);
    void removeKeyFrame(int keyIndex);
    void moveKeyFrame(int keyIndex, int frame);
    void renameKeyFrame(int keyIndex, const QString& name);
    // Turns the frame into a key frame with its interpolated shape and its evaluated pose (the
    // re-optimised one when "optimise pose in every frame" is on). Returns the new key's index.
    int addFrameAsKeyFrame(int frame);

signals:
    // The whole project was replaced (opened, set, restored).
    void projectReplaced();
    void patternChanged();
    void motionSettingsChanged();
    void keyFrameAdded(int keyIndex);
    void keyFrameRemoved(int keyIndex);
    void keyFrameChanged(int keyIndex);
    void currentFrameChanged(int frame);
    // Inside a gesture: the worker's evaluation of the latest edit is in (shownFrameResult()), and
    // at the gesture's end the frame is up to date (views that skipped a stale frame refresh).
    void currentFrameEvaluated();
    void motionEvaluationProgress(int done, int total);
    // motionFrames() now reflects the latest edit.
    void motionEvaluationReady();
    void modifiedChanged(bool modified);
    void filePathChanged(const QString& path);
    void autosaveFailed(const QString& message);

private:
    friend class DocumentEditor;
    friend class Gesture;
    void beginGesture();
    void endGesture();
    // Checks the project with `command`'s value in it and pushes the command; the same value
    // pushes nothing.
    template <class Command>
    void pushEdit(std::unique_ptr<Command> command,
                  const std::function<void(const Project&)>& check);
    enum class Change { Pattern, Motion, KeyFrameAdded, KeyFrameRemoved, KeyFrame };
    // Called by the commands after they changed m_project.
    void changed(Change change, int keyIndex = -1);
    void push(std::unique_ptr<QUndoCommand> command);
    // Throws when `candidate` is not a usable project; returns its editing builder.
    std::unique_ptr<SegmentBuilder> checkedBuilder(const Project& candidate) const;
    void evaluateCurrent();
    // Inside a gesture: the current frame of the latest revision to the worker, unless it has it.
    void requestCurrentFrame() const;
    void frameEvaluated(FrameWorker::Outcome outcome);
    // currentFrameEvaluated() once the views that skipped a stale frame can have a current one.
    void emitCurrentFrameEvaluated();
    void removeRecoveryFile();
    MotionEvaluationOptions editOptions() const;
    // A fold edit of a key frame designed by its rulings: the fold and the design that follows
    // it, as one KeyFrameDesignCommand (the form stays). Returns false for a fold-form key.
    bool pushFoldKeepingDesign(int keyIndex, const FoldParameters& fold, const QString& text);
    // `candidate`'s pattern with every key frame designed by its rulings fitted again (their
    // rulings stay on the paper, their folds follow the crease): the key frames to push with a
    // pattern edit. Throws GeometryError naming the key frame when one cannot follow.
    std::vector<std::pair<int, KeyFrame>> refittedDesigns(const Project& candidate) const;
    // Pushes a pattern command, with the refitted designs in the same undo step.
    template <class Command>
    void pushPatternEdit(std::unique_ptr<Command> command);

    Project m_project;
    QString m_filePath;
    QUndoStack m_undoStack;
    int m_currentFrame = 0;
    int m_gesture = 0;  // 0: no gesture; otherwise the id of the running one
    int m_nextGesture = 1;
    // Open while a gesture that made a key frame lasts: its commands form one undo step.
    std::unique_ptr<UndoMacro> m_gestureMacro;
    mutable std::unique_ptr<SegmentBuilder> m_builder;  // built on demand after a pattern edit
    // The builder a pattern edit was checked with, taken as m_builder when the edit lands.
    std::unique_ptr<SegmentBuilder> m_checkedBuilder;
    MotionEvaluator m_currentEvaluator;            // the current frame, on the GUI thread
    std::shared_ptr<const FrameResult> m_current;  // up to date, or none
    std::shared_ptr<const FrameResult> m_latest;   // the current frame's last completed result
    // A view was given a stale frame (shownFrameResult) and waits for currentFrameEvaluated().
    mutable bool m_viewsBehind = false;
    bool m_waitingForWorker = false;  // inside currentFrameResult()'s wait: no signal from there
    // Declared after what its deliveries touch; it ends (joins its thread) before they go.
    mutable std::unique_ptr<FrameWorker> m_frameWorker;

    // Every frame evaluated in the background; it also counts the project's revisions.
    MotionScheduler m_scheduler;

    QTimer m_autosaveTimer;
    int m_autosaveSeconds = 0;
    RecoveryStore m_recovery;
    quint64 m_autosavedRevision = 0;
};

}  // namespace rotafold::model
