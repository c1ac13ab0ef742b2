// PNG encoding: stb_image_write's container and row filters with zlib's deflate, which is
// several times faster than stb's own at a similar size.
#include "carom/render/png.h"

#include <zlib.h>

#include <cstdlib>

#include "carom/core/atomic_file.h"

namespace {
unsigned char* zlibCompress(unsigned char* data, int len, int* outLen, int /*quality*/) {
  uLongf cap = compressBound(uLong(len));
  auto* out = static_cast<unsigned char*>(std::malloc(cap));
  if (!out) return nullptr;
  // level 2: about as small as stb's level 8 on rendered frames, at a fraction of the time
  if (compress2(out, &cap, data, uLong(len), 2) != Z_OK) {
    std::free(out);
    return nullptr;
  }
  *outLen = int(cap);
  return out;
}
}  // namespace

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_ZLIB_COMPRESS zlibCompress
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>

namespace carom::render {
namespace {
void append(void* ctx, void* data, int size) {
  auto* v = static_cast<std::vector<uint8_t>*>(ctx);
  v->insert(v->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
}
struct FilterSetting {
  // the Paeth filter alone: smooth shading and flat cloth both compress well, and trying all
  // five filters per row (stb's default) costs more than it gains
  FilterSetting() { stbi_write_force_png_filter = 4; }
};
const FilterSetting kFilterSetting;
}  // namespace

std::vector<uint8_t> encodePng(const Image& img) {
  std::vector<uint8_t> out;
  out.reserve(img.rgb.size() / 4);
  if (!stbi_write_png_to_func(append, &out, img.width, img.height, 3, img.rgb.data(), img.width * 3))
    throw std::runtime_error("PNG encoding failed");
  return out;
}

void writePng(const std::string& path, const Image& img) {
  std::vector<uint8_t> bytes = encodePng(img);
  writeBytesAtomic(path, bytes.data(), bytes.size());
}

PngWriterPool::PngWriterPool(int threads, size_t maxQueued) : maxQueued_(maxQueued) {
  for (int i = 0; i < std::max(1, threads); ++i) workers_.emplace_back([this] { work(); });
}

PngWriterPool::~PngWriterPool() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  ready_.notify_all();
  for (auto& t : workers_) t.join();
}

void PngWriterPool::submit(std::string path, Image img) {
  std::unique_lock<std::mutex> lk(mu_);
  space_.wait(lk, [&] { return queue_.size() < maxQueued_ || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back({std::move(path), std::move(img)});
  lk.unlock();
  ready_.notify_one();
}

void PngWriterPool::finish() {
  std::unique_lock<std::mutex> lk(mu_);
  idle_.wait(lk, [&] { return (queue_.empty() && busy_ == 0) || error_; });
  if (error_) std::rethrow_exception(error_);
}

Image PngWriterPool::recycled() {
  std::lock_guard<std::mutex> lk(mu_);
  if (spare_.empty()) return Image();
  Image img = std::move(spare_.back());
  spare_.pop_back();
  return img;
}

size_t PngWriterPool::written() const {
  std::lock_guard<std::mutex> lk(mu_);
  return written_;
}

void PngWriterPool::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lk(mu_);
      ready_.wait(lk, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stop requested and nothing left
      job = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
    }
    space_.notify_one();
    try {
      writePng(job.path, job.img);
      std::lock_guard<std::mutex> lk(mu_);
      ++written_;
      if (spare_.size() < maxQueued_) spare_.push_back(std::move(job.img));
    } catch (...) {
      std::lock_guard<std::mutex> lk(mu_);
      if (!error_) error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lk(mu_);
      --busy_;
    }
    idle_.notify_all();
    space_.notify_all();
  }
}

}  // namespace carom::render
