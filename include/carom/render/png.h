// PNG encoding (stb_image_write with zlib deflate) and a pool that encodes beside the renderer.
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "carom/render/image.h"

namespace carom::render {

// PNG bytes of an RGB image. Fast settings: one fixed row filter, zlib level 2.
std::vector<uint8_t> encodePng(const Image& img);

// Encodes and writes `img` to `path` under a temporary name, then renames it.
void writePng(const std::string& path, const Image& img);

// Encodes and writes PNGs on worker threads while the caller renders the next frame.
// submit() blocks while `maxQueued` images wait, so memory stays bounded. The first error of a
// worker (a full disk, say) is rethrown by the next submit() or by finish().
class PngWriterPool {
 public:
  explicit PngWriterPool(int threads = 2, size_t maxQueued = 4);
  ~PngWriterPool();  // finishes pending writes; errors are dropped (call finish() to see them)
  PngWriterPool(const PngWriterPool&) = delete;
  PngWriterPool& operator=(const PngWriterPool&) = delete;

  void submit(std::string path, Image img);
  // an image whose pixels were written, to render the next frame into (its buffer is reused, so
  // a long sequence does not allocate per frame); an empty image when none is free yet
  Image recycled();
  // waits for every submitted image to be written; rethrows the first worker error
  void finish();
  size_t written() const;

 private:
  void work();
  struct Job {
    std::string path;
    Image img;
  };
  mutable std::mutex mu_;
  std::condition_variable ready_, space_, idle_;
  std::deque<Job> queue_;
  std::vector<Image> spare_;
  std::vector<std::thread> workers_;
  size_t maxQueued_;
  size_t busy_ = 0, written_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace carom::render
