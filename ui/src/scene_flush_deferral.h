#pragma once
// One composition of the window per edit, however many charts the edit changes.
//
// After a QGraphicsScene has processed its changed items it delivers its window's pending
// update request at once (Qt's QGraphicsViewPrivate::dispatchPendingUpdateRequests: the
// window's backing store is painted and flushed inside the scene's queued call). The workbench
// has a scene per chart, so showing another frame, which changes both parameter graphs, painted
// the window two or three times (the fold-angle chart up to four times: the test
// ShowingAnotherFramePaintsEachPaneOnce); with a QOpenGLWidget in the window every flush also
// uploads the dirty part of the window and composes it through OpenGL. While a watched scene's
// queued call runs, this filter holds the window's update request back and posts it again, so
// the window is painted once, when the event loop reaches it: in the same pass of the loop or
// the next, after the other scenes' calls. (A/B at n = 161, GUI thread per crease-drag event:
// 14.3 → 12.6 ms of processor time.)

class QGraphicsView;

namespace rotafold::ui {

// Defers the window flushes that `view`'s scene triggers (see above). Idempotent.
void deferSceneFlushes(QGraphicsView* view);

}  // namespace rotafold::ui
