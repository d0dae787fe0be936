#include "common/peer_watch.h"

#include <algorithm>

#include "common/error.h"

namespace rilo {
namespace {

constexpr std::chrono::milliseconds kLongestNoticeGap{60'000};

long long WholeSeconds(PeerWatch::Clock::duration d) {
  return std::chrono::duration_cast<std::chrono::seconds>(d).count();
}

}  // namespace

PeerWatch::PeerWatch(std::shared_ptr<spdlog::logger> logger, std::string waiting_for,
                     std::chrono::milliseconds timeout, std::chrono::milliseconds notice)
    : logger_(std::move(logger)),
      waiting_for_(std::move(waiting_for)),
      timeout_(timeout),
      notice_(notice) {
  Heard();
}

void PeerWatch::Heard() {
  since_ = Clock::now();
  gap_ = notice_;
  next_notice_ = since_ + gap_;
}

void PeerWatch::Check() {
  const Clock::time_point now = Clock::now();
  if (timeout_.count() > 0 && now - since_ > timeout_) {
    throw PeerLost("gave up waiting for " + waiting_for_ + " after " +
                   std::to_string(WholeSeconds(now - since_)) + " s (deployment.peer_timeout_s = " +
                   std::to_string(WholeSeconds(timeout_)) + ")");
  }
  if (notice_.count() > 0 && now >= next_notice_) {
    gap_ = std::max(notice_, std::min(2 * gap_, kLongestNoticeGap));
    next_notice_ = now + gap_;
    logger_->info("still waiting for {} after {} s", waiting_for_, WholeSeconds(now - since_));
  }
}

}  // namespace rilo
