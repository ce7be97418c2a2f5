#include "rotafold/ui/timeline.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QHelpEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <QToolTip>
#include <algorithm>
#include <cmath>

#include "rotafold/model/document.h"
#include "rotafold/motion.h"
#include "rotafold/ui/viewport_3d.h"

namespace rotafold::ui {

namespace {
constexpr int kMargin = 12;       // left/right space so that end markers are not cut [px]
constexpr int kMarkerRadius = 6;  // [px]
constexpr int kStripHeight = 6;   // the gap colour strip [px]
}  // namespace

TimelineTrack::TimelineTrack(model::Document* document, QWidget* parent)
    : QWidget(parent), m_document(document) {
    setObjectName("TimelineTrack");
    setMouseTracking(true);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    setToolTip(
        tr("Click or drag to scrub. Circles: key frames with shape and pose; squares: key "
           "frames that pin only the pose. The strip shows each frame's mean gap."));
}

QSize TimelineTrack::sizeHint() const {
    return {600, 44};
}

QSize TimelineTrack::minimumSizeHint() const {
    return {200, 44};
}

double TimelineTrack::frameX(int frame) const {
    const int last = std::max(1, m_document->frameCount() - 1);
    return kMargin + (width() - 2.0 * kMargin) * frame / last;
}

int TimelineTrack::frameAt(double x) const {
    const int last = std::max(1, m_document->frameCount() - 1);
    const double fraction = (x - kMargin) / std::max(1.0, width() - 2.0 * kMargin);
    return std::clamp(static_cast<int>(std::lround(fraction * last)), 0,
                      m_document->frameCount() - 1);
}

void TimelineTrack::refreshKeyFrames() {
    std::vector<bool> poseOnly = m_document->keyFrameCount() > 0
                                     ? poseOnlyKeyFrames(m_document->project())
                                     : std::vector<bool>{};
    std::vector<int> frames;
    for (const KeyFrame& key : m_document->project().keyFrames) {
        frames.push_back(key.frame);
    }
    // Repainted when a mark moves or changes its kind: not at every step of a drag.
    if (poseOnly == m_poseOnly && frames == m_keyFramePositions) {
        return;
    }
    m_poseOnly = std::move(poseOnly);
    m_keyFramePositions = std::move(frames);
    update();
}

void TimelineTrack::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    const int frames = m_document->frameCount();
    const double top = 6.0, trackY = 20.0;
    // The gap strip: each frame coloured from green (closed) to red (the motion's largest gap).
    const auto& results = m_document->motionFrames();
    if (static_cast<int>(results.size()) == frames && frames > 0) {
        double largest = 0.0;
        for (const FrameResult& r : results) {
            largest = std::max(largest, r.evaluation.gap.mean);
        }
        for (int f = 0; f < frames; ++f) {
            const double x0 = f == 0 ? frameX(0) : 0.5 * (frameX(f - 1) + frameX(f));
            const double x1 = f + 1 == frames ? frameX(f) : 0.5 * (frameX(f) + frameX(f + 1));
            const double fraction = largest > 0.0 ? results[f].evaluation.gap.mean / largest : 0.0;
            QColor colour = Viewport3D::gapColour(fraction);
            if (!m_document->motionEvaluationCurrent()) {
                colour.setAlpha(110);  // stale until the re-evaluation finishes
            }
            painter.fillRect(QRectF(x0, top, std::max(1.0, x1 - x0), kStripHeight), colour);
        }
    }
    // The groove with a tick every 10 frames.
    painter.setPen(QPen(palette().color(QPalette::Mid), 3));
    painter.drawLine(QPointF(frameX(0), trackY), QPointF(frameX(frames - 1), trackY));
    painter.setPen(QPen(palette().color(QPalette::Text), 1));
    const int tick = frames > 400 ? 50 : 10;
    for (int f = 0; f < frames; f += tick) {
        painter.drawLine(QPointF(frameX(f), trackY + 5), QPointF(frameX(f), trackY + 9));
        if (f % (tick * 2) == 0) {
            painter.drawText(QRectF(frameX(f) - 20, trackY + 9, 40, 14), Qt::AlignCenter,
                             QString::number(f));
        }
    }
    // Key frames.
    const Project& project = m_document->project();
    for (int k = 0; k < static_cast<int>(project.keyFrames.size()); ++k) {
        const QPointF centre(frameX(project.keyFrames[k].frame), trackY);
        painter.setPen(QPen(QColor(30, 30, 30), 1.2));
        painter.setBrush(QColor(250, 250, 250));
        const QRectF box(centre.x() - kMarkerRadius, centre.y() - kMarkerRadius, 2 * kMarkerRadius,
                         2 * kMarkerRadius);
        if (k < static_cast<int>(m_poseOnly.size()) && m_poseOnly[k]) {
            painter.drawRect(box.adjusted(1, 1, -1, -1));
        } else {
            painter.drawEllipse(box);
        }
    }
    // The current frame: a bar across the track.
    const double x = frameX(m_document->currentFrame());
    painter.setPen(QPen(palette().color(QPalette::Highlight), 3));
    painter.drawLine(QPointF(x, top - 4), QPointF(x, trackY + 8));
}

void TimelineTrack::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton) {
        m_document->setCurrentFrame(frameAt(event->position().x()));
    }
}

void TimelineTrack::mouseMoveEvent(QMouseEvent* event) {
    if (event->buttons() & Qt::LeftButton) {
        m_document->setCurrentFrame(frameAt(event->position().x()));
    }
}

bool TimelineTrack::event(QEvent* event) {
    if (event->type() == QEvent::ToolTip) {
        auto* help = static_cast<QHelpEvent*>(event);
        const int frame = frameAt(help->pos().x());
        const int key = m_document->project().keyFrameAt(frame);
        QString text = tr("Frame %1").arg(frame);
        if (key >= 0) {
            text += tr(": key frame “%1” (%2)")
                        .arg(QString::fromStdString(m_document->project().keyFrames[key].name))
                        .arg(key < static_cast<int>(m_poseOnly.size()) && m_poseOnly[key]
                                 ? tr("pose only")
                                 : tr("shape and pose"));
        }
        const auto& results = m_document->motionFrames();
        if (frame < static_cast<int>(results.size())) {
            text += tr("\nmean gap %1 mm").arg(results[frame].evaluation.gap.mean, 0, 'f', 3);
        }
        QToolTip::showText(help->globalPos(), text, this);
        return true;
    }
    return QWidget::event(event);
}

Timeline::Timeline(model::Document* document, QWidget* parent)
    : QWidget(parent), m_document(document) {
    setObjectName("Timeline");
    m_track = new TimelineTrack(document);
    m_timer = new QTimer(this);
    m_timer->setObjectName("PlaybackTimer");
    connect(m_timer, &QTimer::timeout, this, &Timeline::advance);

    auto button = [this](QStyle::StandardPixmap icon, const QString& tip, auto slot) {
        auto* b = new QToolButton;
        b->setIcon(style()->standardIcon(icon));
        b->setToolTip(tip);
        b->setAutoRaise(true);
        connect(b, &QToolButton::clicked, this, slot);
        return b;
    };
    auto* first =
        button(QStyle::SP_MediaSkipBackward, tr("First frame (Home)"), [this] { jumpToEnd(-1); });
    auto* previousKey = button(QStyle::SP_MediaSeekBackward, tr("Previous key frame (Page Up)"),
                               [this] { jumpToKeyFrame(-1); });
    auto* back =
        button(QStyle::SP_ArrowLeft, tr("Previous frame (Left)"), [this] { stepFrames(-1); });
    m_playButton = button(QStyle::SP_MediaPlay, tr("Play/Pause (Space)"), [this] { togglePlay(); });
    m_playButton->setObjectName("PlayButton");
    auto* forward =
        button(QStyle::SP_ArrowRight, tr("Next frame (Right)"), [this] { stepFrames(1); });
    auto* nextKey = button(QStyle::SP_MediaSeekForward, tr("Next key frame (Page Down)"),
                           [this] { jumpToKeyFrame(1); });
    auto* last =
        button(QStyle::SP_MediaSkipForward, tr("Last frame (End)"), [this] { jumpToEnd(1); });

    m_frame = new QSpinBox;
    m_frame->setObjectName("FrameSpinBox");
    m_frame->setToolTip(tr("The current frame"));
    m_frame->setKeyboardTracking(false);
    connect(m_frame, &QSpinBox::valueChanged, this,
            [this](int frame) { m_document->setCurrentFrame(frame); });
    m_frameInfo = new QLabel;
    m_rate = new QSpinBox;
    m_rate->setObjectName("FrameRate");
    m_rate->setRange(1, 120);
    m_rate->setValue(24);
    m_rate->setSuffix(tr(" fps"));
    m_rate->setToolTip(tr("Playback frame rate"));
    connect(m_rate, &QSpinBox::valueChanged, this,
            [this](int fps) { m_timer->setInterval(1000 / fps); });
    m_timer->setInterval(1000 / m_rate->value());
    m_loop = new QCheckBox(tr("Loop"));
    m_loop->setChecked(true);

    auto* controls = new QHBoxLayout;
    controls->setContentsMargins(0, 0, 0, 0);
    for (QWidget* w : {static_cast<QWidget*>(first), static_cast<QWidget*>(previousKey),
                       static_cast<QWidget*>(back), static_cast<QWidget*>(m_playButton),
                       static_cast<QWidget*>(forward), static_cast<QWidget*>(nextKey),
                       static_cast<QWidget*>(last)}) {
        controls->addWidget(w);
    }
    controls->addSpacing(8);
    controls->addWidget(new QLabel(tr("Frame")));
    controls->addWidget(m_frame);
    controls->addWidget(m_frameInfo, 1);
    controls->addWidget(m_rate);
    controls->addWidget(m_loop);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 2, 4, 2);
    layout->addWidget(m_track);
    layout->addLayout(controls);

    connect(m_document, &model::Document::currentFrameChanged, this, &Timeline::refresh);
    connect(m_document, &model::Document::motionEvaluationReady, m_track,
            qOverload<>(&QWidget::update));
    connect(m_document, &model::Document::projectReplaced, this, [this] {
        m_track->refreshKeyFrames();
        refresh();
    });
    for (auto signal : {&model::Document::keyFrameAdded, &model::Document::keyFrameRemoved,
                        &model::Document::keyFrameChanged}) {
        connect(m_document, signal, this, [this] {
            m_track->refreshKeyFrames();
            refreshControls();
        });
    }
    connect(m_document, &model::Document::motionSettingsChanged, this, [this] {
        m_track->refreshKeyFrames();
        refresh();
    });
    if (m_document->keyFrameCount() > 0) {
        m_track->refreshKeyFrames();
        refresh();
    }
}

bool Timeline::isPlaying() const {
    return m_timer->isActive();
}

int Timeline::frameRate() const {
    return m_rate->value();
}

void Timeline::setFrameRate(int framesPerSecond) {
    m_rate->setValue(framesPerSecond);
}

void Timeline::play() {
    if (isPlaying() || m_document->frameCount() < 2) {
        return;
    }
    if (m_document->currentFrame() == m_document->frameCount() - 1) {
        m_document->setCurrentFrame(0);  // play from the start again
    }
    m_timer->start();
    m_playButton->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
    emit playingChanged(true);
}

void Timeline::pause() {
    if (!isPlaying()) {
        return;
    }
    m_timer->stop();
    m_playButton->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
    emit playingChanged(false);
}

void Timeline::togglePlay() {
    isPlaying() ? pause() : play();
}

void Timeline::stepFrames(int delta) {
    m_document->setCurrentFrame(
        std::clamp(m_document->currentFrame() + delta, 0, m_document->frameCount() - 1));
}

void Timeline::jumpToKeyFrame(int direction) {
    const int current = m_document->currentFrame();
    const auto& keys = m_document->project().keyFrames;
    if (direction > 0) {
        for (const KeyFrame& key : keys) {
            if (key.frame > current) {
                m_document->setCurrentFrame(key.frame);
                return;
            }
        }
    } else {
        for (auto it = keys.rbegin(); it != keys.rend(); ++it) {
            if (it->frame < current) {
                m_document->setCurrentFrame(it->frame);
                return;
            }
        }
    }
}

void Timeline::jumpToEnd(int direction) {
    m_document->setCurrentFrame(direction < 0 ? 0 : m_document->frameCount() - 1);
}

void Timeline::advance() {
    const int next = m_document->currentFrame() + 1;
    if (next < m_document->frameCount()) {
        m_document->setCurrentFrame(next);
    } else if (m_loop->isChecked()) {
        m_document->setCurrentFrame(0);
    } else {
        pause();
    }
}

void Timeline::refresh() {
    refreshControls();
    m_track->update();
}

void Timeline::refreshControls() {
    const QSignalBlocker block(m_frame);
    m_frame->setRange(0, std::max(0, m_document->frameCount() - 1));
    m_frame->setValue(m_document->currentFrame());
    const int key = m_document->currentKeyFrame();
    m_frameInfo->setText(
        key >= 0 ? tr("/ %1 · key frame “%2”")
                       .arg(m_document->frameCount() - 1)
                       .arg(QString::fromStdString(m_document->project().keyFrames[key].name))
                 : tr("/ %1 · interpolated").arg(m_document->frameCount() - 1));
}

}  // namespace rotafold::ui
