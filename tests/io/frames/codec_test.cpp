// PNG and JPEG codecs: fixtures written by an independent encoder (Python's
// zlib), round trips, conversions, and corrupt input.
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "frames_testing.h"
#include "objscan/io/image_codec.h"

namespace objscan::io {
namespace {

using namespace testing_frames;
using ::testing::HasSubstr;

Bytes file_bytes(const std::filesystem::path& p) {
  Bytes b;
  read_file_bytes(p, b);
  return b;
}

TEST(PngCodec, DecodesFixtureDepthBitExact) {
  ImageU16 depth;
  read_png_u16(io_fixture("open3d_tiny/depth/00002.png"), depth);
  ASSERT_EQ(depth.width(), kFixtureWidth);
  ASSERT_EQ(depth.height(), kFixtureHeight);
  for (int y = 0; y < depth.height(); ++y)
    for (int x = 0; x < depth.width(); ++x) ASSERT_EQ(depth(x, y), fixture_depth_raw(x, y, 2)) << x << "," << y;
}

TEST(PngCodec, DecodesFixtureColour) {
  ImageRgb8 color;
  read_color_image(io_fixture("open3d_tiny/image/00001.png"), color);
  ASSERT_EQ(color.width(), kFixtureWidth);
  for (int y = 0; y < color.height(); ++y)
    for (int x = 0; x < color.width(); ++x) ASSERT_EQ(color(x, y), fixture_color(x, y, 1));
}

TEST(PngCodec, ReadsHeader) {
  const PngInfo info = read_png_info(file_bytes(io_fixture("png_variants/palette8.png")), "p");
  EXPECT_EQ(info.width, 4);
  EXPECT_EQ(info.height, 3);
  EXPECT_EQ(info.bit_depth, 8);
  EXPECT_TRUE(info.palette);
  EXPECT_EQ(read_png_info(file_bytes(io_fixture("open3d_tiny/depth/00000.png")), "d").bit_depth, 16);
}

TEST(PngCodec, ConvertsEveryColourTypeToRgb) {
  for (const char* name : {"rgba8.png", "palette8.png", "rgb16.png"}) {
    ImageRgb8 img;
    read_color_image(io_fixture(std::string("png_variants/") + name), img);
    ASSERT_EQ(img.width(), 4) << name;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) {
        const Rgb8 expected{static_cast<std::uint8_t>(10 * x), static_cast<std::uint8_t>(50 * y), 200};
        ASSERT_EQ(img(x, y), expected) << name << " at " << x << "," << y;
      }
  }
  for (const char* name : {"grey8.png", "grey_alpha8.png"}) {
    ImageRgb8 img;
    read_color_image(io_fixture(std::string("png_variants/") + name), img);
    const std::uint8_t g = 10 * 3 + 50 * 2;
    EXPECT_EQ(img(3, 2), (Rgb8{g, g, g})) << name;
  }
}

TEST(PngCodec, U16RoundTripIsBitExactIncludingExtremes) {
  std::mt19937 rng(7);
  ImageU16 img(37, 23);
  for (std::size_t i = 0; i < img.size(); ++i) img.data()[i] = static_cast<std::uint16_t>(rng());
  img(0, 0) = 0;
  img(1, 0) = 65535;
  img(2, 0) = 0x0102;  // byte order would show
  for (int level : {0, 3, 9}) {
    Bytes png;
    encode_png_u16(img, png, {level, level != 0});
    ImageU16 back;
    decode_png_u16(png, back, "mem");
    EXPECT_EQ(back, img) << "level " << level;
  }
}

TEST(PngCodec, U8AndRgbRoundTrip) {
  const ImageRgb8 color = textured_color(31, 17, 3);
  Bytes png;
  encode_png_rgb(color, png);
  ImageRgb8 back;
  decode_png_rgb(png, back, "mem");
  EXPECT_EQ(back, color);

  ImageU8 grey(9, 5);
  for (std::size_t i = 0; i < grey.size(); ++i) grey.data()[i] = static_cast<std::uint8_t>(i * 5);
  encode_png_u8(grey, png);
  ImageU8 grey_back;
  decode_png_u8(png, grey_back, "mem");
  EXPECT_EQ(grey_back, grey);
}

TEST(PngCodec, DecodingReusesTheBuffer) {
  const Bytes png = file_bytes(io_fixture("open3d_tiny/depth/00000.png"));
  ImageU16 depth;
  decode_png_u16(png, depth, "a");
  const std::uint16_t* data = depth.data();
  decode_png_u16(png, depth, "a");
  EXPECT_EQ(depth.data(), data);
}

TEST(PngCodec, TruncatedFileIsFormatErrorNamingIt) {
  const auto path = io_fixture("bad/truncated_depth.png");
  ImageU16 depth;
  const std::string msg = error_of<FormatError>([&] { read_png_u16(path, depth); });
  EXPECT_THAT(msg, HasSubstr(path.string()));
}

TEST(PngCodec, WrongTypesAndGarbageAreFormatErrors) {
  ImageU16 depth;
  EXPECT_THAT(error_of<FormatError>([&] { read_png_u16(io_fixture("bad/color_rgb.png"), depth); }),
              HasSubstr("expected a 16-bit greyscale PNG, found 8-bit RGB"));
  ImageRgb8 color;
  const auto garbage = io_fixture("bad/not_an_image.png");
  EXPECT_THAT(error_of<FormatError>([&] { read_color_image(garbage, color); }), HasSubstr(garbage.string()));
  EXPECT_THAT(error_of<FormatError>([&] { decode_png_rgb({}, color, "empty.png"); }), HasSubstr("empty.png"));
}

TEST(PngCodec, AHeaderTheFileCannotHoldIsRefusedBeforeAllocating) {
  // Found by fuzz_png: 30 bytes whose header says 11280x12680, 16-bit grey
  // (430 MB once converted to RGB).
  const Bytes lie =
      file_bytes(objscan::testing::fixtures_dir().parent_path() / "fuzz/png/regression-header-larger-than-file");
  ImageRgb8 color;
  EXPECT_THAT(error_of<FormatError>([&] { decode_png_rgb(lie, color, "lie.png"); }),
              HasSubstr("lie.png: PNG header says 11280x12680 (286060800 bytes of pixels), more than "
                        "its 30 bytes can hold"));
  EXPECT_EQ(color.size(), 0u);
  // The bound is deflate's (1032:1): the most compressible real image, all
  // zeros at the highest level, still decodes.
  ImageU16 zeros(2000, 1500);
  std::fill(zeros.data(), zeros.data() + zeros.size(), std::uint16_t{0});
  Bytes png;
  encode_png_u16(zeros, png, PngEncodeOptions{.compression_level = 9});
  ImageU16 back;
  decode_png_u16(png, back, "zeros.png");
  EXPECT_EQ(back.width(), 2000);
  EXPECT_GT(png.size() * 1032, zeros.size() * 2);
}

TEST(PngCodec, MissingFileIsIoError) {
  ImageU16 depth;
  EXPECT_THAT(error_of<IoError>([&] { read_png_u16("/nonexistent/d.png", depth); }),
              HasSubstr("/nonexistent/d.png"));
}

TEST(JpegCodec, RoundTripIsWithinJpegError) {
  const ImageRgb8 color = textured_color(64, 48, 1);
  Bytes jpg;
  encode_jpeg(color, jpg, {95, true});
  EXPECT_EQ(sniff_image_type(jpg), ImageFileType::kJpeg);
  ImageRgb8 back;
  decode_jpeg_rgb(jpg, back, "mem.jpg");
  ASSERT_EQ(back.width(), 64);
  ASSERT_EQ(back.height(), 48);
  const ColorError e = color_error(back, color);
  EXPECT_LT(e.mean, 2.0);
  EXPECT_LT(e.max, 32);
  EXPECT_GT(e.max, 0);  // lossy: identical output would mean nothing was encoded
}

TEST(JpegCodec, QualityTradesSizeForError) {
  const ImageRgb8 color = textured_color(96, 64, 2);
  Bytes low, high;
  encode_jpeg(color, low, {30, true});
  encode_jpeg(color, high, {98, false});
  EXPECT_LT(low.size(), high.size());
  ImageRgb8 a, b;
  decode_jpeg_rgb(low, a, "low");
  decode_jpeg_rgb(high, b, "high");
  EXPECT_GT(color_error(a, color).mean, color_error(b, color).mean);
}

TEST(JpegCodec, TruncatedOrCorruptIsFormatError) {
  Bytes jpg;
  encode_jpeg(textured_color(64, 48, 4), jpg);
  Bytes half(jpg.begin(), jpg.begin() + static_cast<std::ptrdiff_t>(jpg.size() / 2));
  ImageRgb8 img;
  EXPECT_THAT(error_of<FormatError>([&] { decode_jpeg_rgb(half, img, "half.jpg"); }),
              HasSubstr("half.jpg: corrupt JPEG"));
  Bytes junk = {0xFF, 0xD8, 0xFF, 0x00, 0x12, 0x34};
  EXPECT_THAT(error_of<FormatError>([&] { decode_color(junk, img, "junk.jpg"); }), HasSubstr("junk.jpg"));
  EXPECT_THAT(error_of<FormatError>([&] { decode_jpeg_rgb({}, img, "none.jpg"); }), HasSubstr("none.jpg"));
}

TEST(Codecs, SniffsSignatures) {
  EXPECT_EQ(sniff_image_type(file_bytes(io_fixture("png_variants/grey8.png"))), ImageFileType::kPng);
  const Bytes text = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_EQ(sniff_image_type(text), ImageFileType::kUnknown);
}

TEST(Codecs, EncodeOptionsAreChecked) {
  Bytes out;
  const ImageRgb8 img = textured_color(8, 8, 0);
  EXPECT_THROW(encode_jpeg(img, out, {0, true}), InvalidArgument);
  EXPECT_THROW(encode_png_rgb(img, out, {10, true}), InvalidArgument);
  EXPECT_THROW(encode_png_rgb(ImageRgb8(), out), InvalidArgument);
}

TEST(Codecs, FileHelpersWriteAtomically) {
  const auto dir = objscan::testing::make_temp_dir("codec_files");
  const ImageU16 depth = synthetic_depth_mm(20, 10, 1);
  write_png_u16(dir / "d.png", depth);
  write_jpeg(dir / "c.jpg", textured_color(20, 10, 1));
  write_png_rgb(dir / "c.png", textured_color(20, 10, 1));
  ImageU16 back;
  read_png_u16(dir / "d.png", back);
  EXPECT_EQ(back, depth);
  ImageRgb8 c;
  read_color_image(dir / "c.jpg", c);
  EXPECT_EQ(c.width(), 20);
  read_color_image(dir / "c.png", c);
  EXPECT_EQ(c, textured_color(20, 10, 1));
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 3);  // no temporaries left
}

}  // namespace
}  // namespace objscan::io
