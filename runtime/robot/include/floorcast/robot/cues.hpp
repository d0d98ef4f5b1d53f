#pragma once
// The robot's spoken and played announcements (the reference robot's "Jukebox", appendix X):
// Cue is what happened, CuePlayer::play() the seam that says it. play() never blocks the
// loop: an implementation starts the sound and returns (runtime/robot/src/jukebox.cpp plays
// data/sounds WAV files through aplay, or speaks the text through espeak-ng; fakes record).
#include <string>

namespace floorcast::robot {

enum class Cue {
  start,  // the route is planned and the robot sets off
  progress_25,
  progress_50,
  progress_75,
  arrived,
  lift_wait,  // at the lift door, waiting for the car
  lift_enter,
  lift_ride,
  lift_leave,
  lost,         // stopped: relocalizing
  relocalized,  // found again, resuming
  low_battery,
  blocked,  // the way is blocked: replanning
  stopped,  // the operator stopped the robot
};

inline const char* to_string(Cue c) {
  switch (c) {
    case Cue::start:
      return "start";
    case Cue::progress_25:
      return "progress-25";
    case Cue::progress_50:
      return "progress-50";
    case Cue::progress_75:
      return "progress-75";
    case Cue::arrived:
      return "progress-100";  // data/sounds/progress-100.wav
    case Cue::lift_wait:
      return "lift-wait";
    case Cue::lift_enter:
      return "lift-enter";
    case Cue::lift_ride:
      return "lift-ride";
    case Cue::lift_leave:
      return "lift-leave";
    case Cue::lost:
      return "lost";
    case Cue::relocalized:
      return "relocalized";
    case Cue::low_battery:
      return "low-battery";
    case Cue::blocked:
      return "blocked";
    case Cue::stopped:
      return "stopped";
  }
  return "?";
}

class CuePlayer {
 public:
  virtual ~CuePlayer() = default;
  // Announces `cue`; `text` is what it says in words (for speech and the console). Returns at
  // once.
  virtual void play(Cue cue, const std::string& text) = 0;
};

}  // namespace floorcast::robot
