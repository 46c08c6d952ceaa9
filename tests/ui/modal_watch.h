#pragma once
// Modal dialogs and popup menus run their own event loop (exec): onNext<T> polls
// with a timer for the next visible one of type T and acts on it. It gives up
// after 15 s, or once the returned Watch is marked cancelled (no dialog was expected).
#include <QApplication>
#include <QMenu>
#include <QTimer>

#include <functional>
#include <memory>
#include <type_traits>

namespace jw::testing {

struct Watch {
  bool seen = false;
  bool cancelled = false;
};

template <class T>
std::shared_ptr<Watch> onNext(std::function<void(T*)> act) {
  auto w = std::make_shared<Watch>();
  auto* timer = new QTimer;
  auto tries = std::make_shared<int>(0);
  QObject::connect(timer, &QTimer::timeout, [timer, w, tries, act] {
    T* d = nullptr;
    if constexpr (std::is_base_of_v<QMenu, T>)
      d = qobject_cast<T*>(QApplication::activePopupWidget());
    else
      d = qobject_cast<T*>(QApplication::activeModalWidget());
    if (d && d->isVisible() && !w->cancelled) {
      w->seen = true;
      timer->stop();
      timer->deleteLater();
      act(d);
      return;
    }
    if (w->cancelled || ++*tries > 750) {
      timer->stop();
      timer->deleteLater();
    }
  });
  timer->start(20);
  return w;
}

}  // namespace jw::testing
