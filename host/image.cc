#include "host/image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "host/atomic_file.h"
#include "host/error.h"

namespace vrc::host {

namespace {

std::string Extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void WriteOiio(const std::string& path, uint32_t w, uint32_t h, int channels,
               OIIO::TypeDesc file_type, OIIO::TypeDesc mem_type,
               const void* pixels) {
  AtomicFile file(path);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw FileError(path, "format", Extension(path), "cannot write this format");
  OIIO::ImageSpec spec(static_cast<int>(w), static_cast<int>(h), channels, file_type);
  if (!out->open(file.temp_path(), spec) ||
      !out->write_image(mem_type, pixels) || !out->close()) {
    throw FileError(path, "save", "", out->geterror());
  }
  file.Commit();
}

}  // namespace

Finish ParseFinish(const std::string& s, const std::string& option) {
  if (s == "over") return Finish::kOver;
  if (s == "paper") return Finish::kPaper;
  throw Error(option + " '" + s + "': expected over or paper");
}

void CheckImagePath(const std::string& path, const std::string& option) {
  const std::string e = Extension(path);
  if (e != ".png" && e != ".tif" && e != ".tiff" && e != ".exr") {
    throw Error(option + " '" + path +
                "': unknown image extension (use .png, .tif or .exr)");
  }
}

FloatImage Normalize(const RenderResult& r) {
  if (!r.fixed_point) return r.real;
  const AccumImage& a = r.accum;
  FloatImage f(a.width, a.height);
  const double one = static_cast<double>(1u << (a.bits - 1));
  const double cmax = 255.0 * one / 128.0;
  for (uint64_t i = 0; i < uint64_t{a.width} * a.height; ++i) {
    for (int c = 0; c < 3; ++c) f.data[4 * i + c] = a.data[4 * i + c] / cmax;
    f.data[4 * i + 3] = a.data[4 * i + 3] / one;
  }
  return f;
}

RgbImage FinishImage(const FloatImage& f, const DisplayOptions& d) {
  RgbImage img;
  img.width = f.width;
  img.height = f.height;
  img.data.resize(uint64_t{f.width} * f.height * 3);
  for (uint64_t i = 0; i < uint64_t{f.width} * f.height; ++i) {
    const double o = f.data[4 * i + 3];
    for (int c = 0; c < 3; ++c) {
      const double col = f.data[4 * i + c];
      double x;
      if (d.finish == Finish::kOver) {
        x = col + (1.0 - o) * d.background[c];
      } else {
        x = o > 0 ? col / o : d.background[c];
      }
      img.data[3 * i + c] = static_cast<float>(std::clamp(x, 0.0, 1.0));
    }
  }
  return img;
}

RgbImage Resample(const RgbImage& in, const DisplayOptions& d) {
  if (d.scale == 1 && !d.has_center) return in;
  RgbImage out;
  out.width = std::max<uint32_t>(1, static_cast<uint32_t>(std::lround(in.width * d.scale)));
  out.height = std::max<uint32_t>(1, static_cast<uint32_t>(std::lround(in.height * d.scale)));
  out.data.resize(uint64_t{out.width} * out.height * 3);
  // The render point shown at the output's centre.
  const double cx = d.has_center ? d.center_x : in.width / 2.0;
  const double cy = d.has_center ? d.center_y : in.height / 2.0;
  for (uint32_t y = 0; y < out.height; ++y) {
    for (uint32_t x = 0; x < out.width; ++x) {
      // Render coordinates of this output pixel's centre.
      const double sx = cx + (x + 0.5 - out.width / 2.0) / d.scale;
      const double sy = cy + (y + 0.5 - out.height / 2.0) / d.scale;
      float* o = &out.data[(uint64_t{y} * out.width + x) * 3];
      if (sx < 0 || sy < 0 || sx >= in.width || sy >= in.height) {
        for (int c = 0; c < 3; ++c) o[c] = static_cast<float>(d.background[c]);
        continue;
      }
      if (!d.bilinear) {
        const uint64_t i = uint64_t(sy) * in.width + uint64_t(sx);
        for (int c = 0; c < 3; ++c) o[c] = in.data[3 * i + c];
        continue;
      }
      const double fx = std::clamp(sx - 0.5, 0.0, in.width - 1.0);
      const double fy = std::clamp(sy - 0.5, 0.0, in.height - 1.0);
      const uint32_t x0 = static_cast<uint32_t>(fx), y0 = static_cast<uint32_t>(fy);
      const uint32_t x1 = std::min(x0 + 1, in.width - 1), y1 = std::min(y0 + 1, in.height - 1);
      const double tx = fx - x0, ty = fy - y0;
      for (int c = 0; c < 3; ++c) {
        auto px = [&](uint32_t xx, uint32_t yy) {
          return in.data[(uint64_t{yy} * in.width + xx) * 3 + c];
        };
        o[c] = static_cast<float>((1 - ty) * ((1 - tx) * px(x0, y0) + tx * px(x1, y0)) +
                                  ty * ((1 - tx) * px(x0, y1) + tx * px(x1, y1)));
      }
    }
  }
  return out;
}

RgbImage Display(const RenderResult& r, const DisplayOptions& d) {
  return Resample(FinishImage(Normalize(r), d), d);
}

void WriteImage(const RgbImage& img, const std::string& path) {
  CheckImagePath(path, "-o");
  const std::string e = Extension(path);
  if (e == ".exr") {
    WriteOiio(path, img.width, img.height, 3, OIIO::TypeDesc::HALF,
              OIIO::TypeDesc::FLOAT, img.data.data());
  } else if (e == ".png") {
    std::vector<uint8_t> px(img.data.size());
    for (size_t i = 0; i < px.size(); ++i) {
      px[i] = static_cast<uint8_t>(std::lround(img.data[i] * 255.0f));
    }
    WriteOiio(path, img.width, img.height, 3, OIIO::TypeDesc::UINT8,
              OIIO::TypeDesc::UINT8, px.data());
  } else {
    std::vector<uint16_t> px(img.data.size());
    for (size_t i = 0; i < px.size(); ++i) {
      px[i] = static_cast<uint16_t>(std::lround(img.data[i] * 65535.0f));
    }
    WriteOiio(path, img.width, img.height, 3, OIIO::TypeDesc::UINT16,
              OIIO::TypeDesc::UINT16, px.data());
  }
}

void WriteAccum(const AccumImage& a, const std::string& path) {
  if (Extension(path) == ".raw") {
    WriteFileAtomic(path, a.data.data(), a.data.size() * 2);
    return;
  }
  const std::string e = Extension(path);
  if (e != ".png" && e != ".tif" && e != ".tiff") {
    throw Error("--accum-out '" + path +
                "': use .raw, or .png or .tif for a 16-bit RGBA image");
  }
  WriteOiio(path, a.width, a.height, 4, OIIO::TypeDesc::UINT16,
            OIIO::TypeDesc::UINT16, a.data.data());
}

RgbImage ReadImage(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw FileError(path, "open", "", OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.width > 65536 ||
      spec.height > 65536) {
    throw FileError(path, "size", std::to_string(spec.width) + "x" +
                                      std::to_string(spec.height), "out of range");
  }
  std::vector<float> all(uint64_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) {
    throw FileError(path, "read", "", in->geterror());
  }
  RgbImage img;
  img.width = static_cast<uint32_t>(spec.width);
  img.height = static_cast<uint32_t>(spec.height);
  img.data.resize(uint64_t{img.width} * img.height * 3);
  for (uint64_t i = 0; i < uint64_t{img.width} * img.height; ++i) {
    for (int c = 0; c < 3; ++c) {
      img.data[3 * i + c] = all[i * spec.nchannels + std::min(c, spec.nchannels - 1)];
    }
  }
  return img;
}

}  // namespace vrc::host
