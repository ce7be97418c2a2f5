#pragma once
// The timeline: every frame of the motion on a track, key frames marked (circle: shape and pose,
// square: pose only, as in the paper's Fig. 8), the mean gap of each frame as a colour strip,
// play/pause at a frame rate, step and jump. Scrubbing sets the document's current frame.

#include <QWidget>
#include <vector>

class QCheckBox;
class QSpinBox;
class QTimer;
class QToolButton;
class QLabel;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class TimelineTrack : public QWidget {
    Q_OBJECT

public:
    explicit TimelineTrack(model::Document* document, QWidget* parent = nullptr);
    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;
    // Where frame `frame` sits on the track (widget x), and the frame under a widget x.
    double frameX(int frame) const;
    int frameAt(double x) const;
    // Recomputed after key-frame edits: which key frames pin only the pose.
    void refreshKeyFrames();
    const std::vector<bool>& poseOnly() const { return m_poseOnly; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    bool event(QEvent* event) override;  // tooltips name the key frame under the mouse

private:
    model::Document* m_document;
    std::vector<bool> m_poseOnly;
    std::vector<int> m_keyFramePositions;  // the frames of the marks last painted
};

class Timeline : public QWidget {
    Q_OBJECT

public:
    explicit Timeline(model::Document* document, QWidget* parent = nullptr);

    TimelineTrack* track() const { return m_track; }
    bool isPlaying() const;
    int frameRate() const;
    void setFrameRate(int framesPerSecond);

    void play();
    void pause();
    void togglePlay();
    void stepFrames(int delta);          // clamped to the motion
    void jumpToKeyFrame(int direction);  // the next (+1) or previous (−1) key frame
    void jumpToEnd(int direction);       // the first (−1) or last (+1) frame

signals:
    void playingChanged(bool playing);

private:
    void advance();
    void refresh();
    // The frame number and the text beside it, without repainting the track.
    void refreshControls();

    model::Document* m_document;
    TimelineTrack* m_track;
    QTimer* m_timer;
    QToolButton* m_playButton;
    QSpinBox* m_frame;
    QSpinBox* m_rate;
    QCheckBox* m_loop;
    QLabel* m_frameInfo;
};

}  // namespace rotafold::ui
