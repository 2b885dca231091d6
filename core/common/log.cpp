#include "common/log.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>

namespace fluidbed::log {
namespace {
std::shared_ptr<spdlog::sinks::basic_file_sink_mt> g_file_sink;
}

void init(const std::string& level) {
  auto logger = spdlog::get("fluidbed");
  if (!logger) {
    logger = std::make_shared<spdlog::logger>("fluidbed", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    spdlog::set_default_logger(logger);
  }
  logger->set_pattern("[%H:%M:%S.%e] %^%l%$: %v");
  logger->set_level(spdlog::level::from_str(level));
  // Every line at info and above is flushed at once: a killed run keeps its log (lines come
  // seconds apart, so the flush costs nothing measurable).
  logger->flush_on(spdlog::level::info);
}

void add_file(const std::string& path) {
  remove_file();
  g_file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, /*truncate=*/false);
  g_file_sink->set_pattern("[%Y-%m-%d %H:%M:%S.%e] %l: %v");
  spdlog::default_logger()->sinks().push_back(g_file_sink);
}

void remove_file() {
  if (!g_file_sink) return;
  auto& sinks = spdlog::default_logger()->sinks();
  std::erase(sinks, std::static_pointer_cast<spdlog::sinks::sink>(g_file_sink));
  g_file_sink->flush();
  g_file_sink.reset();
}

}  // namespace fluidbed::log
