// A stand-in for the part of TaskScheduler (A. Arkhipenko, github.com/arkhipenko/TaskScheduler)
// that seed 001's Listing 1 uses, written after the library's documented semantics, for the test
// suite only (TaskScheduler is not a Debian package, and nothing is downloaded at build time):
//   Scheduler               a chain of tasks, in the order they were added
//   Task(interval, iterations, callback, scheduler, enable)
//                           a task of `interval` ms, run `iterations` times (TASK_FOREVER: -1),
//                           added to `scheduler`'s chain, enabled if `enable`
//   Scheduler::startNow()   every enabled task becomes due now (its first run at the next pass)
//   Scheduler::execute()    one pass over the chain: each enabled task whose interval has
//                           passed since its last scheduled start runs once; its next start is the
//                           last one plus the interval (TaskScheduler's default TASK_SCHEDULE: a
//                           late task catches up, the schedule does not drift), on millis()
// Not here: the library's other scheduling options, status requests, sleep on idle, priorities,
// micros() resolution, dynamic add/delete.
#pragma once
#include <Arduino.h>

#define TASK_FOREVER (-1)

class Scheduler;

class Task {
 public:
  Task(unsigned long interval, long iterations, void (*callback)(), Scheduler* scheduler,
       bool enable);
  void enable() {
    enabled_ = true;
    previousMillis_ = millis() - interval_;  // due at once
  }
  void disable() { enabled_ = false; }
  bool isEnabled() const { return enabled_; }

 private:
  friend class Scheduler;
  unsigned long interval_;
  long iterations_;
  void (*callback_)();
  bool enabled_;
  unsigned long previousMillis_ = 0;
  Task* next_ = nullptr;
};

class Scheduler {
 public:
  void addTask(Task& task) {
    task.next_ = nullptr;
    if (!first_) {
      first_ = &task;
    } else {
      Task* t = first_;
      while (t->next_) t = t->next_;
      t->next_ = &task;
    }
  }
  void startNow() {
    for (Task* t = first_; t; t = t->next_) {
      if (t->enabled_) t->enable();
    }
  }
  bool execute() {
    bool idle = true;
    for (Task* t = first_; t; t = t->next_) {
      if (!t->enabled_ || t->iterations_ == 0) continue;
      if (millis() - t->previousMillis_ < t->interval_) continue;
      t->previousMillis_ += t->interval_;
      if (t->iterations_ > 0) --t->iterations_;
      if (t->callback_) t->callback_();
      idle = false;
    }
    return idle;
  }

 private:
  Task* first_ = nullptr;
};

inline Task::Task(unsigned long interval, long iterations, void (*callback)(),
                  Scheduler* scheduler, bool enable)
    : interval_(interval), iterations_(iterations), callback_(callback), enabled_(enable) {
  if (scheduler) scheduler->addTask(*this);
  if (enable) previousMillis_ = millis() - interval_;
}
