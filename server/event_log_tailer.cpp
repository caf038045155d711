#include "server/event_log_tailer.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

namespace liqsphd {

EventLogTailer::EventLogTailer(std::filesystem::path file, std::uint64_t offset)
    : file_(std::move(file)), offset_(offset) {}

std::vector<EventLogTailer::Line> EventLogTailer::poll(std::size_t max_bytes) {
  std::vector<Line> out;
  if (shrank_) return out;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file_, ec);
  if (ec) return out;  // not there yet
  if (size < offset_) {
    shrank_ = true;
    return out;
  }
  if (size == offset_) return out;
  std::ifstream in(file_, std::ios::binary);
  if (!in) return out;
  in.seekg(static_cast<std::streamoff>(offset_));
  // at most max_bytes, unless the first line alone is longer: then all there is
  const std::size_t left = static_cast<std::size_t>(size - offset_);
  std::string chunk(std::min(left, max_bytes), '\0');
  in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  chunk.resize(static_cast<std::size_t>(in.gcount()));
  if (chunk.find('\n') == std::string::npos && chunk.size() < left) {
    std::string rest(left - chunk.size(), '\0');
    in.read(rest.data(), static_cast<std::streamsize>(rest.size()));
    rest.resize(static_cast<std::size_t>(in.gcount()));
    chunk += rest;
  }

  std::size_t at = 0;
  while (at < chunk.size()) {
    const std::size_t nl = chunk.find('\n', at);
    if (nl == std::string::npos) break;  // still being written
    if (at > 0 && nl + 1 > max_bytes) break;  // the rest waits; a first line is read whole
    const std::string_view text(chunk.data() + at, nl - at);
    at = nl + 1;
    try {
      const auto j = nlohmann::json::parse(text);
      if (!j.is_object() || !j.contains("type") || !j["type"].is_string() || !j.contains("data")) {
        ++malformed_;
        continue;
      }
      Line line;
      line.seq = j.value("seq", std::int64_t{0});
      line.type = j["type"].get<std::string>();
      line.data = j["data"].dump();
      line.at = j.value("at", 0.0);
      // a suspended run's end is not the last line: --resume appends after it
      if (line.type == "end") ended_ = j["data"].value("status", std::string()) != "suspended";
      out.push_back(std::move(line));
    } catch (const nlohmann::json::exception&) {
      ++malformed_;
    }
  }
  offset_ += at;
  return out;
}

}  // namespace liqsphd
