#include "firmware/app/slot_files.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

#include "firmware/common/checksum.hpp"

namespace walkreach::app {
namespace {

constexpr std::uint32_t kStateMagic = 0x42415257;  // "WRAB"
constexpr std::uint32_t kStateVersion = 1;

struct StateFile {
  std::uint32_t magic;
  std::uint32_t version;
  std::int32_t active;
  std::uint32_t generation[2];
  std::uint32_t size[2];
  std::uint32_t crc;  // CRC-32 of the fields above
};

const char* slot_name(int slot) { return slot == 0 ? "slot-a.bin" : "slot-b.bin"; }

bool read_all(const char* path, std::uint8_t* out, std::size_t size) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, out + done, size - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return done == size;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Exactly 64 hex digits in text[0, n), whitespace allowed before and after.
bool parse_key_hex(const char* text, std::size_t n, std::uint8_t key[32]) {
  std::size_t i = 0;
  while (i < n && is_space(text[i])) ++i;
  int digits = 0;
  for (; i < n && hex_value(text[i]) >= 0; ++i, ++digits) {
    if (digits == 64) return false;
    const int v = hex_value(text[i]);
    if (digits % 2 == 0) key[digits / 2] = static_cast<std::uint8_t>(v << 4);
    else key[digits / 2] = static_cast<std::uint8_t>(key[digits / 2] | v);
  }
  while (i < n && is_space(text[i])) ++i;
  return digits == 64 && i == n;
}

}  // namespace

const char* name(PublicKeyStatus s) {
  switch (s) {
    case PublicKeyStatus::ok: return "ok";
    case PublicKeyStatus::unreadable: return "unreadable";
    case PublicKeyStatus::not_64_hex_digits: return "not_64_hex_digits";
    case PublicKeyStatus::non_canonical: return "non_canonical";
    case PublicKeyStatus::not_on_curve: return "not_on_curve";
    case PublicKeyStatus::small_order: return "small_order";
  }
  return "unknown";
}

const char* describe(PublicKeyStatus s) {
  switch (s) {
    case PublicKeyStatus::ok: return "a usable Ed25519 public key";
    case PublicKeyStatus::unreadable: return "neither 64 hex digits nor a readable file";
    case PublicKeyStatus::not_64_hex_digits: return "the file does not hold exactly 64 hex digits";
    case PublicKeyStatus::non_canonical: return canopen::describe(canopen::PointStatus::non_canonical);
    case PublicKeyStatus::not_on_curve: return canopen::describe(canopen::PointStatus::not_on_curve);
    case PublicKeyStatus::small_order: return canopen::describe(canopen::PointStatus::small_order);
  }
  return "unknown";
}

PublicKeyStatus load_public_key(const char* arg, std::uint8_t key[32]) {
  char text[160] = {};
  std::size_t n = std::strlen(arg);
  if (n == 64 && parse_key_hex(arg, n, key)) {
    // the key itself
  } else {
    FILE* f = std::fopen(arg, "r");
    if (f == nullptr) return PublicKeyStatus::unreadable;
    n = std::fread(text, 1, sizeof text, f);
    std::fclose(f);
    if (n == sizeof text || !parse_key_hex(text, n, key)) return PublicKeyStatus::not_64_hex_digits;
  }
  switch (canopen::check_public_key(key)) {
    case canopen::PointStatus::ok: return PublicKeyStatus::ok;
    case canopen::PointStatus::non_canonical: return PublicKeyStatus::non_canonical;
    case canopen::PointStatus::not_on_curve: return PublicKeyStatus::not_on_curve;
    case canopen::PointStatus::small_order: return PublicKeyStatus::small_order;
  }
  return PublicKeyStatus::not_on_curve;
}

bool load_public_key_or_report(const char* arg, std::uint8_t key[32]) {
  const PublicKeyStatus s = load_public_key(arg, key);
  if (s == PublicKeyStatus::ok) return true;
  std::fprintf(stderr, "walkreach-controller: --public-key %s: refused: %s: %s\n", arg, name(s), describe(s));
  return false;
}

void SlotFiles::path_of(const char* base, char* out, std::size_t size) const {
  std::snprintf(out, size, "%s/%s%s", dir_, prefix_, base);
}

bool SlotFiles::open(const char* dir, const char* prefix) {
  std::snprintf(dir_, sizeof dir_, "%s", dir);
  std::snprintf(prefix_, sizeof prefix_, "%s", prefix);
  struct stat st {};
  if (::stat(dir_, &st) != 0 || !S_ISDIR(st.st_mode)) {
    error_ = "state directory does not exist";
    return false;
  }
  // The worker runs at normal priority: storage must never compete with the tick.
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
  pthread_attr_setschedpolicy(&attr, SCHED_OTHER);
  sched_param normal{};
  pthread_attr_setschedparam(&attr, &normal);
  const bool started = sem_init(&job_, 0, 0) == 0 && pthread_create(&worker_, &attr, &SlotFiles::worker_main, this) == 0;
  pthread_attr_destroy(&attr);
  if (!started) {
    error_ = "cannot start the storage worker";
    return false;
  }
  return true;
}

canopen::SlotState SlotFiles::load(const canopen::SlotBuffers& buffers) {
  canopen::SlotState s;
  char path[256];
  path_of("ab-state", path, sizeof path);
  StateFile f{};
  if (!read_all(path, reinterpret_cast<std::uint8_t*>(&f), sizeof f)) return s;
  if (f.magic != kStateMagic || f.version != kStateVersion || f.crc != crc32(&f, offsetof(StateFile, crc))) return s;
  s.active = static_cast<std::int8_t>(f.active);
  for (int i = 0; i < 2; ++i) {
    s.generation[i] = f.generation[i];
    s.size[i] = f.size[i];
    if (s.size[i] == 0 || s.size[i] > buffers.capacity) {
      s.size[i] = 0;
      continue;
    }
    path_of(slot_name(i), path, sizeof path);
    if (!read_all(path, buffers.image[i], s.size[i])) s.size[i] = 0;
  }
  return s;
}

bool SlotFiles::write_atomic(const char* name, const std::uint8_t* data, std::size_t size) {
  char path[256], tmp[260];
  path_of(name, path, sizeof path);
  std::snprintf(tmp, sizeof tmp, "%s.tmp", path);
  const int fd = ::open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const bool ok = done == size && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok || ::rename(tmp, path) != 0) {
    ::unlink(tmp);
    return false;
  }
  const int dfd = ::open(dir_, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

bool SlotFiles::commit() {
  if (!write_atomic(slot_name(slot_), image_, size_)) return false;
  StateFile f{};
  f.magic = kStateMagic;
  f.version = kStateVersion;
  f.active = state_.active;
  for (int i = 0; i < 2; ++i) {
    f.generation[i] = state_.generation[i];
    f.size[i] = state_.size[i];
  }
  f.crc = crc32(&f, offsetof(StateFile, crc));
  return write_atomic("ab-state", reinterpret_cast<const std::uint8_t*>(&f), sizeof f);
}

void* SlotFiles::worker_main(void* self) {
  auto* files = static_cast<SlotFiles*>(self);
  for (;;) {
    while (sem_wait(&files->job_) != 0) {
    }
    const bool ok = files->commit();
    files->result_.store(static_cast<int>(ok ? Result::done : Result::failed));
  }
  return nullptr;
}

bool SlotFiles::begin_commit(int slot, const std::uint8_t* image, std::size_t size, const canopen::SlotState& state) {
  if (result_.load() == static_cast<int>(Result::pending) && image_ != nullptr) return false;  // one at a time
  slot_ = slot;
  image_ = image;
  size_ = size;
  state_ = state;
  result_.store(static_cast<int>(Result::pending));
  sem_post(&job_);
  return true;
}

canopen::SlotStore::Result SlotFiles::poll_commit() {
  const auto r = static_cast<Result>(result_.load());
  if (r != Result::pending) image_ = nullptr;
  return r;
}

}  // namespace walkreach::app
