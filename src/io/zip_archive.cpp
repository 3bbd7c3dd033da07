#include "io/zip_archive.h"

#include <zip.h>

#include "volcast/error.h"

namespace volcast::io {

namespace {

std::string zipError(zip_error_t* e) {
  const std::string s = zip_error_strerror(e);
  zip_error_fini(e);
  return s;
}

struct FileCloser {
  void operator()(zip_file_t* f) const {
    if (f) zip_fclose(f);
  }
};

}  // namespace

ZipArchive::ZipArchive(std::span<const std::byte> bytes, std::string name)
    : name_(std::move(name)) {
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &err);
  if (!src) throwBadInput(name_, "zip", "a readable zip archive", zipError(&err));
  archive_.reset(zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &err));
  if (!archive_) {
    zip_source_free(src);
    throwBadInput(name_, "zip", "a readable zip archive", zipError(&err));
  }
  zip_error_fini(&err);
  const zip_int64_t n = zip_get_num_entries(archive_.get(), 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(archive_.get(), zip_uint64_t(i), 0, &st) != 0) {
      throwBadInput(name_, "zip entry " + std::to_string(i), "a readable entry",
                    zip_strerror(archive_.get()));
    }
    ZipMember m;
    m.name = st.valid & ZIP_STAT_NAME ? st.name : "";
    m.method = st.valid & ZIP_STAT_COMP_METHOD ? uint16_t(st.comp_method) : 0;
    m.size = st.valid & ZIP_STAT_SIZE ? st.size : 0;
    m.compressedSize = st.valid & ZIP_STAT_COMP_SIZE ? st.comp_size : 0;
    m.index = zip_uint64_t(i);
    if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) && st.encryption_method != ZIP_EM_NONE) {
      throwBadInput(name_, "zip entry " + m.name, "an unencrypted member", "encryption");
    }
    members_.push_back(std::move(m));
  }
}

void ZipArchive::Discard::operator()(zip* z) const noexcept {
  zip_discard(z);
}

std::string ZipArchive::read(const ZipMember& m, uint64_t n, bool whole) const {
  const std::string field = "zip member " + m.name;
  std::unique_ptr<zip_file_t, FileCloser> f(zip_fopen_index(archive_.get(), m.index, 0));
  if (!f) throwBadInput(name_, field, "a readable member", zip_strerror(archive_.get()));
  std::string out(std::size_t(n), '\0');
  uint64_t got = 0;
  while (got < n) {
    const zip_int64_t r = zip_fread(f.get(), out.data() + got, n - got);
    if (r < 0) throwBadInput(name_, field, "an intact member", zip_file_strerror(f.get()));
    if (r == 0) break;
    got += uint64_t(r);
  }
  if (whole) {
    char extra;  // more than declared: a lying size
    if (got != n || zip_fread(f.get(), &extra, 1) != 0) {
      throwBadInput(name_, field, std::to_string(m.size) + " bytes (its declared size)",
                    got != n ? std::to_string(got) : "more");
    }
  }
  out.resize(std::size_t(got));
  return out;
}

std::string ZipArchive::extract(const ZipMember& m, uint64_t maxBytes) const {
  if (m.size > maxBytes) {
    throwBadInput(name_, "zip member " + m.name, "at most " + std::to_string(maxBytes) + " bytes",
                  std::to_string(m.size) + " (declared, not expanded)");
  }
  return read(m, m.size, true);
}

std::string ZipArchive::extractPrefix(const ZipMember& m, uint64_t n) const {
  return read(m, std::min(n, m.size), false);
}

}  // namespace volcast::io
