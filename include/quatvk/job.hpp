// What every job's validate() returns, batch (engine.hpp) and animation (anim_jobs.hpp) alike.
#pragma once

#include <string>
#include <utility>

namespace quatvk {

// ok, or what is wrong, naming the job and the argument. No exception: a per-frame path need not
// throw (anim::Frame::add returns it); Engine::run and submit throw InvalidInput with the message.
struct JobResult {
    bool ok = true;
    std::string message;
    explicit operator bool() const { return ok; }
    static JobResult failure(std::string why) { return {false, std::move(why)}; }
};

}  // namespace quatvk
