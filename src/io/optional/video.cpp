// MP4 movies through FFmpeg (include/volcast/video.h): libx264 H.264 (or MPEG-4 Part 2 where the
// library has no H.264 encoder), 4:2:0 BT.709 from the PNG's 8-bit sRGB pixels, written to the
// atomic output's temporary file and renamed when the trailer is written.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <vector>

#include "volcast/error.h"
#include "volcast/output_file.h"
#include "volcast/video.h"

namespace volcast {

namespace {

// The frame rate as a rational: the NTSC rates (29.97 = 30000/1001, 23.976, 59.94) exactly,
// anything else as av_d2q gives it.
AVRational frameRate(double fps) {
  const double n = std::round(fps * 1.001);
  if (n >= 1 && std::fabs(n * 1000.0 / 1001.0 - fps) <= 1e-4 * fps && std::fabs(n - fps) > 1e-9) {
    return {int(n * 1000), 1001};
  }
  return av_d2q(fps, 1001000);
}

std::string avError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

// The encoder to use: H.264 in software when there is one, else MPEG-4 Part 2 (always built in);
// or the one asked for by name.
const AVCodec* chooseEncoder(const std::string& asked = "") {
  if (!asked.empty()) return avcodec_find_encoder_by_name(asked.c_str());
  for (const char* name : {"libx264", "libopenh264"})
    if (const AVCodec* c = avcodec_find_encoder_by_name(name)) return c;
  return avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}

}  // namespace

VideoSupport videoSupport() {
  VideoSupport s;
  const AVCodec* c = chooseEncoder();
  s.available = c != nullptr;
  if (c) {
    s.encoder = c->name;
    s.codec = c->id == AV_CODEC_ID_H264 ? "H.264" : "MPEG-4 Part 2";  // the fallback
  }
  s.library = "libavcodec " AV_STRINGIFY(LIBAVCODEC_VERSION);
  return s;
}

struct VideoWriter::Impl {
  explicit Impl(const std::string& p) : out(p, "output"), path(p) {}
  ~Impl() {
    sws_freeContext(sws);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
  [[noreturn]] void fail(const std::string& what, int code) const {
    throw Error(ErrorKind::Runtime, path + ": " + what + ": " + avError(code));
  }
  void openCodec(const AVCodec* c, int width, int height, const VideoOptions& o);
  void encode(AVFrame* f);  // null flushes

  AtomicOutput out;
  std::string path, encoder, codecName;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::vector<uint8_t> rgb;
  int64_t frames = 0;
  bool finished = false;
};

void VideoWriter::Impl::openCodec(const AVCodec* c, int width, int height, const VideoOptions& o) {
  codec = avcodec_alloc_context3(c);
  if (!codec) throw std::bad_alloc();
  const AVRational rate = frameRate(o.fps);
  codec->width = width;
  codec->height = height;
  codec->pix_fmt = AV_PIX_FMT_YUV420P;
  codec->time_base = av_inv_q(rate);
  codec->framerate = rate;
  // The pixels are sRGB-encoded; BT.709 shares sRGB's primaries.
  codec->color_range = AVCOL_RANGE_MPEG;
  codec->colorspace = AVCOL_SPC_BT709;
  codec->color_primaries = AVCOL_PRI_BT709;
  codec->color_trc = AVCOL_TRC_IEC61966_2_1;
  if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* opts = nullptr;
  if (c->id == AV_CODEC_ID_H264) {
    av_dict_set_int(&opts, "crf", o.crf, 0);
    av_dict_set(&opts, "preset", "medium", 0);
  } else {
    codec->flags |= AV_CODEC_FLAG_QSCALE;  // MPEG-4: near the best quality it has
    codec->global_quality = FF_QP2LAMBDA * 2;
  }
  const int rc = avcodec_open2(codec, c, &opts);
  av_dict_free(&opts);
  if (rc < 0) fail(std::string("opening the ") + c->name + " encoder", rc);
  encoder = c->name;
  codecName = c->id == AV_CODEC_ID_H264 ? "H.264" : c->long_name ? c->long_name : c->name;
  stream = avformat_new_stream(format, nullptr);
  if (!stream) throw std::bad_alloc();
  stream->time_base = codec->time_base;
  stream->avg_frame_rate = rate;
  stream->r_frame_rate = rate;
  if (const int r = avcodec_parameters_from_context(stream->codecpar, codec); r < 0)
    fail("stream parameters", r);
}

void VideoWriter::Impl::encode(AVFrame* f) {
  int rc = avcodec_send_frame(codec, f);
  if (rc < 0) fail("encoding", rc);
  for (;;) {
    rc = avcodec_receive_packet(codec, packet);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
    if (rc < 0) fail("encoding", rc);
    av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    rc = av_interleaved_write_frame(format, packet);  // takes the packet's reference
    if (rc < 0) fail("write failed", rc);
  }
}

VideoWriter::VideoWriter(const std::string& path, int width, int height,
                         const VideoOptions& options)
    : impl_(std::make_unique<Impl>(path)) {
  checkVideoSize(width, height, "video size");
  if (!(options.fps >= 1e-3 && options.fps <= 1000)) {
    throw Error(ErrorKind::Usage,
                "--fps: expected 0.001 to 1000, found " + std::to_string(options.fps));
  }
  if (options.crf < 0 || options.crf > 51) {
    throw Error(ErrorKind::Usage, "--crf: expected 0 to 51, found " + std::to_string(options.crf));
  }
  av_log_set_level(AV_LOG_ERROR);  // our own messages; the encoders' statistics stay quiet
  Impl& m = *impl_;
  const std::string& temp = m.out.tempPath();
  // The temporary file's name has no .mp4: the muxer is named.
  int rc = avformat_alloc_output_context2(&m.format, nullptr, "mp4", temp.c_str());
  if (rc < 0 || !m.format) m.fail("the MP4 muxer", rc);
  const AVCodec* c = chooseEncoder(options.encoder);
  if (!c) {
    throw Error(ErrorKind::Runtime,
                path + ": libavcodec has no encoder '" +
                    (options.encoder.empty() ? "libx264 or mpeg4" : options.encoder) + "'");
  }
  m.openCodec(c, width, height, options);
  rc = avio_open(&m.format->pb, temp.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) m.fail("opening the temporary file", rc);
  AVDictionary* muxOpts = nullptr;
  av_dict_set(&muxOpts, "movflags", "+faststart", 0);  // the index first: plays while loading
  rc = avformat_write_header(m.format, &muxOpts);
  av_dict_free(&muxOpts);
  if (rc < 0) m.fail("writing the MP4 header", rc);
  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (!m.frame || !m.packet) throw std::bad_alloc();
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = width;
  m.frame->height = height;
  if (const int r = av_frame_get_buffer(m.frame, 0); r < 0) m.fail("frame buffer", r);
  m.sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                         SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr,
                         nullptr);
  if (!m.sws) throw Error(ErrorKind::Runtime, path + ": swscale could not start");
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(m.sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
  m.rgb.resize(std::size_t(width) * std::size_t(height) * 3);
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const Image& image) {
  Impl& m = *impl_;
  if (m.finished) throw Error(ErrorKind::Runtime, m.path + ": write after finish");
  if (image.width() != m.codec->width || image.height() != m.codec->height) {
    throw Error(ErrorKind::Runtime, m.path + ": frame size changed");
  }
  // The PNG's bytes (sRGB, straight alpha), composited over black.
  const std::vector<uint8_t> rgba = toSrgba8(image);
  for (std::size_t i = 0, n = rgba.size() / 4; i < n; ++i) {
    const unsigned a = rgba[4 * i + 3];
    for (int c = 0; c < 3; ++c)
      m.rgb[3 * i + std::size_t(c)] = uint8_t((rgba[4 * i + std::size_t(c)] * a + 127) / 255);
  }
  if (const int r = av_frame_make_writable(m.frame); r < 0) m.fail("frame buffer", r);
  const uint8_t* src[1] = {m.rgb.data()};
  const int stride[1] = {3 * image.width()};
  sws_scale(m.sws, src, stride, 0, image.height(), m.frame->data, m.frame->linesize);
  m.frame->pts = m.frames++;
  m.encode(m.frame);
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.encode(nullptr);
  int rc = av_write_trailer(m.format);
  if (rc < 0) m.fail("writing the MP4 trailer", rc);
  if (m.format->pb->error < 0) m.fail("write failed", m.format->pb->error);
  rc = avio_closep(&m.format->pb);
  if (rc < 0) m.fail("write failed", rc);
  m.finished = true;
  m.out.commit();
}

const std::string& VideoWriter::encoder() const noexcept {
  return impl_->encoder;
}

const std::string& VideoWriter::codec() const noexcept {
  return impl_->codecName;
}

int64_t VideoWriter::frames() const noexcept {
  return impl_->frames;
}

}  // namespace volcast
