#include "scene_flush_deferral.h"

#include <QCoreApplication>
#include <QEvent>
#include <QGraphicsScene>
#include <QGraphicsView>
#include <QPointer>
#include <QWidget>

namespace rotafold::ui {

namespace {

class SceneFlushDeferral : public QObject {
public:
    explicit SceneFlushDeferral(QObject* parent) : QObject(parent) {}

protected:
    bool eventFilter(QObject* watched, QEvent* event) override {
        if (event->type() == QEvent::MetaCall && m_depth == 0 &&
            qobject_cast<QGraphicsScene*>(watched) != nullptr) {
            // Run the scene's queued call here, with the application-wide filter that holds
            // back the update requests it delivers; returning true tells Qt the event was
            // delivered (filters installed on the scene after this one have seen it already).
            ++m_depth;
            QCoreApplication::instance()->installEventFilter(this);
            watched->event(event);
            QCoreApplication::instance()->removeEventFilter(this);
            --m_depth;
            return true;
        }
        if (event->type() == QEvent::UpdateRequest && m_depth > 0 && watched->isWidgetType() &&
            static_cast<QWidget*>(watched)->isWindow()) {
            // The delivered request is gone from the queue while the window's repaint manager
            // still counts it as sent (and posts no other): post its replacement, at the low
            // priority Qt posts its own with, so that it follows the other scenes' calls.
            QCoreApplication::postEvent(watched, new QEvent(QEvent::UpdateRequest),
                                        Qt::LowEventPriority);
            return true;
        }
        return false;
    }

private:
    int m_depth = 0;
};

SceneFlushDeferral* deferral() {
    static QPointer<SceneFlushDeferral> instance;
    if (instance.isNull()) {
        instance = new SceneFlushDeferral(QCoreApplication::instance());
    }
    return instance.data();
}

}  // namespace

void deferSceneFlushes(QGraphicsView* view) {
    if (QGraphicsScene* scene = view->scene()) {
        scene->removeEventFilter(deferral());  // installed once
        scene->installEventFilter(deferral());
    }
}

}  // namespace rotafold::ui
