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

}  // namespace

bool SlotFiles::open(const char* dir) {
  std::snprintf(dir_, sizeof dir_, "%s", dir);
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
  std::snprintf(path, sizeof path, "%s/ab-state", dir_);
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
    std::snprintf(path, sizeof path, "%s/%s", dir_, slot_name(i));
    if (!read_all(path, buffers.image[i], s.size[i])) s.size[i] = 0;
  }
  return s;
}

bool SlotFiles::write_atomic(const char* name, const std::uint8_t* data, std::size_t size) {
  char path[256], tmp[256];
  std::snprintf(path, sizeof path, "%s/%s", dir_, name);
  std::snprintf(tmp, sizeof tmp, "%s/%s.tmp", dir_, name);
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
