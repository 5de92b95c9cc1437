// python/src/interruptible.hpp — a long pipeline call that Ctrl-C can interrupt.
//
// The pipeline has no cancellation hook (its stages are TBB loops over immutable inputs), so a
// long call runs on a worker thread with the GIL released, while the calling thread waits for it
// in 50 ms slices; after each slice it takes the GIL back and runs Python's signal handlers
// (PyErr_CheckSignals). When a handler raises (KeyboardInterrupt on SIGINT), the call raises at
// once and the worker is abandoned: it runs to its end in the background, its result (or error)
// discarded. It owns (shared_ptr) everything it reads, so nothing it uses is freed under it and
// it never touches a Python object. The module's atexit hook (joinAbandoned) waits for abandoned
// workers before the interpreter shuts down.
//
//   py::dict d = toPython(runInterruptible([scene] { return pipeline::...(scene->env()); }));
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>
#include <exception>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace lnss::python {

//! Workers whose caller was interrupted; joined at interpreter exit (joinAbandoned).
struct AbandonedWorkers {
  std::mutex mutex;
  std::vector<std::thread> threads;
  static AbandonedWorkers& instance() {
    static AbandonedWorkers* w = new AbandonedWorkers;  // never destroyed: threads may outlive main
    return *w;
  }
};

//! How many abandoned workers are still running or not yet joined.
inline std::size_t abandonedCount() {
  AbandonedWorkers& w = AbandonedWorkers::instance();
  std::lock_guard<std::mutex> g(w.mutex);
  return w.threads.size();
}

//! Waits (GIL released) for every abandoned worker.
inline void joinAbandoned() {
  std::vector<std::thread> threads;
  {
    AbandonedWorkers& w = AbandonedWorkers::instance();
    std::lock_guard<std::mutex> g(w.mutex);
    threads.swap(w.threads);
  }
  pybind11::gil_scoped_release release;
  for (std::thread& t : threads) t.join();
}

/*! Runs `work` (a callable returning a C++ value, capturing by value) on a worker thread with
 *  the GIL released and returns its result; rethrows its exception. Raises the Python error a
 *  signal handler set (KeyboardInterrupt) within ~50 ms of the signal. */
template <class F>
auto runInterruptible(F work) -> std::invoke_result_t<F&> {
  using R = std::invoke_result_t<F&>;
  auto promise = std::make_shared<std::promise<R>>();
  std::future<R> done = promise->get_future();
  std::thread worker([promise, work = std::move(work)]() mutable {
    try {
      if constexpr (std::is_void_v<R>) {
        work();
        promise->set_value();
      } else {
        promise->set_value(work());
      }
    } catch (...) {
      promise->set_exception(std::current_exception());
    }
  });
  {
    pybind11::gil_scoped_release release;
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      pybind11::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        {
          AbandonedWorkers& w = AbandonedWorkers::instance();
          std::lock_guard<std::mutex> g(w.mutex);
          w.threads.push_back(std::move(worker));
        }
        throw pybind11::error_already_set();
      }
    }
  }
  worker.join();
  return done.get();
}

}  // namespace lnss::python
