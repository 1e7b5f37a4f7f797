// What every job's validate() returns, batch (engine.hpp) and animation (anim_jobs.hpp) alike.
#pragma once

#include <string>
#include <utility>

namespace quatvk {

// ok, or what is wrong, naming the job and the argument. No exception: a per-frame path need not
// throw (anim::Frame::add returns it); Engine::run and submit throw InvalidInput with the message.
// [[nodiscard]]: a dropped result would be a job silently not recorded.
struct [[nodiscard]] JobResult {
    bool ok = true;
    std::string message;
    explicit operator bool() const { return ok; }
    static JobResult failure(std::string why) { return {false, std::move(why)}; }
    // For a caller that wants an exception instead (set-up code, scripts, tests): throws
    // quatvk::InvalidInput with the message when not ok.
    void throw_if_failed() const;
};

}  // namespace quatvk
