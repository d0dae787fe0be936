// Role loggers: one spdlog logger per role ("learner", "actor", "discriminator", "train"),
// writing "[time] [role] [level] message" to stderr. Roles log what a user must hear about
// while they run (waiting for a peer, traffic they drop); results go to metrics and stdout.
// Thread safety: RoleLogger may be called from any thread; spdlog loggers are thread-safe.
#ifndef RILO_COMMON_LOGGING_H_
#define RILO_COMMON_LOGGING_H_

#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace rilo {

// The logger of `role`, made on first use and shared afterwards.
std::shared_ptr<spdlog::logger> RoleLogger(const std::string& role);

}  // namespace rilo

#endif  // RILO_COMMON_LOGGING_H_
