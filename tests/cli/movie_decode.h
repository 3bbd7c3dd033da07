// Decoding a movie in the tests with FFmpeg's libraries (built with VOLCAST_TEST_VIDEO): every
// frame as 8-bit RGB through the stream's own colour matrix, the frame count and rate the
// container states, and PSNR against the PNG's pixels.
#pragma once

#ifdef VOLCAST_TEST_VIDEO
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace volcast::movietest {

struct Movie {
  std::string codec;
  int width = 0, height = 0;
  AVRational rate{0, 1};                     // the stream's average frame rate
  int64_t statedFrames = 0;                  // the container's frame count
  std::vector<std::vector<uint8_t>> frames;  // RGB24, row 0 at the top
  std::string error;
};

inline std::vector<uint8_t> toRgb(const AVFrame* f, const AVCodecContext* c) {
  SwsContext* sws = sws_getContext(
      f->width, f->height, AVPixelFormat(f->format), f->width, f->height, AV_PIX_FMT_RGB24,
      SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr);
  const int cs = c->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709 : SWS_CS_DEFAULT;
  const int* table = sws_getCoefficients(cs);
  sws_setColorspaceDetails(sws, table, c->color_range == AVCOL_RANGE_JPEG, table, 1, 0, 1 << 16,
                           1 << 16);
  std::vector<uint8_t> rgb(std::size_t(f->width) * std::size_t(f->height) * 3);
  uint8_t* dst[1] = {rgb.data()};
  const int stride[1] = {3 * f->width};
  sws_scale(sws, f->data, f->linesize, 0, f->height, dst, stride);
  sws_freeContext(sws);
  return rgb;
}

inline Movie decodeMovie(const std::string& path) {
  Movie m;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) {
    m.error = "cannot open " + path;
    return m;
  }
  avformat_find_stream_info(fmt, nullptr);
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (si < 0) {
    m.error = "no video stream";
    avformat_close_input(&fmt);
    return m;
  }
  AVStream* st = fmt->streams[si];
  const AVCodec* dec = avcodec_find_decoder(st->codecpar->codec_id);
  AVCodecContext* c = avcodec_alloc_context3(dec);
  avcodec_parameters_to_context(c, st->codecpar);
  avcodec_open2(c, dec, nullptr);
  m.codec = dec->name;
  m.width = c->width;
  m.height = c->height;
  m.rate = st->avg_frame_rate;
  m.statedFrames = st->nb_frames;
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  const auto drain = [&] {
    while (avcodec_receive_frame(c, frame) == 0)
      m.frames.push_back(toRgb(frame, c));
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si && avcodec_send_packet(c, pkt) == 0) drain();
    av_packet_unref(pkt);
  }
  avcodec_send_packet(c, nullptr);
  drain();
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&c);
  avformat_close_input(&fmt);
  return m;
}

// PSNR of RGB24 against RGBA8 (the PNG's bytes, opaque), peak 255.
inline double psnr(const std::vector<uint8_t>& rgb, const std::vector<uint8_t>& rgba) {
  double se = 0;
  const std::size_t n = rgb.size() / 3;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = double(rgb[3 * i + c]) - double(rgba[4 * i + c]);
      se += d * d;
    }
  const double mse = se / double(3 * n);
  return mse == 0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace volcast::movietest
#endif
