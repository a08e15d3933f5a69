#include "host/can/dbc.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace walkreach::host {

Dbc read_dbc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Dbc dbc;
  const std::regex bo(R"(^BO_ (\d+) (\w+): (\d+) \w+\s*$)");
  const std::regex sg(R"(^ SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([-\d.eE+]+),([-\d.eE+]+)\) \[[^\]]*\] \"([^\"]*)\" .*$)");
  const std::regex val(R"(^VAL_ (\d+) (\w+) (.*);\s*$)");
  const std::regex pair(R"((-?\d+) \"([^\"]*)\")");
  std::string line;
  DbcMessage* current = nullptr;
  for (int number = 1; std::getline(in, line); ++number) {
    std::smatch m;
    const std::string where = path + ":" + std::to_string(number);
    if (line.rfind("BO_ ", 0) == 0) {
      if (!std::regex_match(line, m, bo)) throw std::runtime_error(where + ": unreadable BO_ line");
      DbcMessage& msg = dbc.messages[static_cast<std::uint32_t>(std::stoul(m[1]))];
      msg.name = m[2];
      msg.dlc = std::stoi(m[3]);
      current = &msg;
    } else if (line.rfind(" SG_ ", 0) == 0) {
      if (!std::regex_match(line, m, sg) || current == nullptr) throw std::runtime_error(where + ": unreadable SG_ line");
      DbcSignal s;
      s.name = m[1], s.start = std::stoi(m[2]), s.length = std::stoi(m[3]), s.is_signed = m[4] == "-";
      s.factor = std::stod(m[5]), s.offset = std::stod(m[6]), s.unit = m[7];
      if (s.length < 1 || s.length > 64 || s.start + s.length > 64)
        throw std::runtime_error(where + ": signal outside the 8 data bytes");
      current->signals.push_back(s);
    } else if (line.rfind("VAL_ ", 0) == 0) {
      if (!std::regex_match(line, m, val)) throw std::runtime_error(where + ": unreadable VAL_ line");
      auto msg = dbc.messages.find(static_cast<std::uint32_t>(std::stoul(m[1])));
      if (msg == dbc.messages.end()) throw std::runtime_error(where + ": VAL_ for an unknown message");
      const std::string pairs = m[3];
      for (DbcSignal& s : msg->second.signals)
        if (s.name == m[2].str())
          for (std::sregex_iterator it(pairs.begin(), pairs.end(), pair), end; it != end; ++it)
            s.values[std::stoll((*it)[1])] = (*it)[2];
    } else if (line.empty() || line[0] != ' ') {
      current = nullptr;
    }
  }
  return dbc;
}

const DbcMessage* decode_signals(const Dbc& dbc, const canopen::CanFrame& f, std::vector<DecodedSignal>& out) {
  out.clear();
  const auto it = dbc.messages.find(f.id);
  if (it == dbc.messages.end() || f.dlc != it->second.dlc) return nullptr;
  std::uint64_t raw = 0;
  for (int i = 0; i < 8; ++i) raw |= static_cast<std::uint64_t>(f.data[i]) << (8 * i);
  for (const DbcSignal& s : it->second.signals) {
    const std::uint64_t v = s.length == 64 ? raw : (raw >> s.start) & ((1ull << s.length) - 1);
    long long x = static_cast<long long>(v);
    if (s.is_signed && s.length < 64 && ((v >> (s.length - 1)) & 1)) x -= 1ll << s.length;
    const auto name = s.values.find(x);
    out.push_back({&s, x, static_cast<double>(x) * s.factor + s.offset, name != s.values.end() ? &name->second : nullptr});
  }
  return &it->second;
}

std::string decode_frame(const Dbc& dbc, const canopen::CanFrame& f) {
  const auto it = dbc.messages.find(f.id);
  if (it == dbc.messages.end()) return "unknown id";
  const DbcMessage& msg = it->second;
  if (f.dlc != msg.dlc) return msg.name + ": dlc " + std::to_string(f.dlc) + ", expected " + std::to_string(msg.dlc);
  std::vector<DecodedSignal> signals;
  decode_signals(dbc, f, signals);
  std::string out = msg.name;
  for (const DecodedSignal& d : signals) {
    const DbcSignal& s = *d.signal;
    char b[96];
    if (d.label != nullptr) std::snprintf(b, sizeof b, " %s=%s", s.name.c_str(), d.label->c_str());
    else if (s.factor == 1.0 && s.offset == 0.0) std::snprintf(b, sizeof b, " %s=%lld", s.name.c_str(), d.raw);
    else std::snprintf(b, sizeof b, " %s=%.6g", s.name.c_str(), d.value);
    out += b;
    if (!s.unit.empty() && d.label == nullptr) out += " " + s.unit;
  }
  return out;
}

}  // namespace walkreach::host
