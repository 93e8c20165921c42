// frames.csv parser (tools/common/dataset.h): what hpe synth writes is read
// back exactly; malformed files are refused with the line they fail on.
#include "tools/common/dataset.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/common/image_io.h"

namespace hpe::dataset {
namespace {

const std::string kHeader =
    "frame,time_us,left,right,colour,disparity,mask,raw,pan,tilt,roll,x_mm,y_mm,z_mm,person,lighting,sequence,"
    "scenario,exposure,body_yaw\n";

TEST(FramesCsv, ReadsWhatSynthWrites) {
  const std::string text = kHeader +
                           "0,0,left/000000.pgm,right/000000.pgm,colour/000000.ppm,disparity/000000.pfm,"
                           "mask/000000.pgm,,,,,,,,-1,daylight,0,demo,1.1195,\n"
                           "1,66667,left/000001.pgm,right/000001.pgm,colour/000001.ppm,,,,-12.500,3.250,0.000,"
                           "10.50,-204.43,2382.00,7,lamp,0,demo,1.0,-3.750\r\n"
                           "\n";
  std::vector<FrameRecord> f;
  std::string err;
  ASSERT_TRUE(ParseFramesCsv(text, "/d", &f, &err)) << err;
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].frame, 0);
  EXPECT_EQ(f[0].left, "/d/left/000000.pgm");
  EXPECT_EQ(f[0].disparity, "/d/disparity/000000.pfm");
  EXPECT_EQ(f[0].mask, "/d/mask/000000.pgm");
  EXPECT_EQ(f[0].person, -1);
  EXPECT_FALSE(f[0].pan.has_value());
  EXPECT_FALSE(f[0].z_mm.has_value());
  EXPECT_EQ(f[1].time_us, 66667);
  EXPECT_EQ(f[1].colour, "/d/colour/000001.ppm");
  EXPECT_TRUE(f[1].disparity.empty());
  EXPECT_TRUE(f[1].mask.empty());
  EXPECT_DOUBLE_EQ(*f[1].pan, -12.5);
  EXPECT_DOUBLE_EQ(*f[1].tilt, 3.25);
  EXPECT_DOUBLE_EQ(*f[1].z_mm, 2382.0);
  EXPECT_EQ(f[1].person, 7);
  EXPECT_EQ(f[1].lighting, "lamp");
}

TEST(FramesCsv, OnlyTheFiveRequiredColumnsAreNeeded) {
  std::vector<FrameRecord> f;
  std::string err;
  ASSERT_TRUE(ParseFramesCsv("colour,right,left,time_us,frame\nc.ppm,r.pgm,l.pgm,5,9\n", "", &f, &err)) << err;
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].frame, 9);
  EXPECT_EQ(f[0].time_us, 5);
  EXPECT_EQ(f[0].left, "l.pgm");
  EXPECT_EQ(f[0].person, -1);
}

struct Bad {
  const char* name;
  std::string text;
  const char* message;
};

TEST(FramesCsv, RefusesMalformedFilesWithTheLine) {
  const std::string row = "0,0,l.pgm,r.pgm,c.ppm";
  const std::string h = "frame,time_us,left,right,colour";
  const std::vector<Bad> bad = {
      {"empty", "", "frames.csv is empty"},
      {"no colour column", "frame,time_us,left,right\n0,0,a,b\n", "header has no 'colour' column"},
      {"no frames", h + "\n", "has no frames"},
      {"short row", h + "\n0,0,l.pgm,r.pgm\n", "line 2: 4 fields, the header has 5"},
      {"long row", h + "\n" + row + ",x\n", "line 2: 6 fields"},
      {"frame not an integer", h + "\nzero,0,l.pgm,r.pgm,c.ppm\n", "line 2: frame and time_us must be integers"},
      {"time overflow", h + "\n0,99999999999999999999,l.pgm,r.pgm,c.ppm\n", "frame and time_us must be integers"},
      {"empty file name", h + "\n0,0,,r.pgm,c.ppm\n", "'left' must be a file name inside the dataset directory"},
      {"parent directory", h + "\n" + row + "\n1,0,../x.pgm,r.pgm,c.ppm\n", "line 3: 'left' must be a file name"},
      {"absolute path", h + "\n0,0,l.pgm,/etc/passwd,c.ppm\n", "'right' must be a file name"},
      {"mask outside", h + ",mask\n" + row + ",../../m.pgm\n", "'mask' must be a file name"},
      {"disparity absolute", h + ",disparity\n" + row + ",/d.pfm\n", "'disparity' must be a file name"},
      {"pan not a number", h + ",pan\n" + row + ",left\n", "'pan' is not a number"},
      {"pan not finite", h + ",pan\n" + row + ",nan\n", "'pan' is not a number"},
      {"z infinite", h + ",z_mm\n" + row + ",inf\n", "'z_mm' is not a number"},
      {"z absurd", h + ",z_mm\n" + row + ",1e300\n", "'z_mm' is 1e+300, outside -1000000..1000000"},
      {"pan beyond a turn", h + ",pan\n" + row + ",181\n", "'pan' is 181, outside -180..180"},
      {"trailing junk", h + ",tilt\n" + row + ",1.5x\n", "'tilt' is not a number"},
      {"person not an integer", h + ",person\n" + row + ",1.5\n", "'person' is not an integer"},
  };
  for (const Bad& b : bad) {
    std::vector<FrameRecord> f;
    std::string err;
    EXPECT_FALSE(ParseFramesCsv(b.text, "/d", &f, &err)) << b.name;
    EXPECT_NE(err.find(b.message), std::string::npos) << b.name << ": " << err;
  }
}

TEST(Dataset, MissingDirectoryOrCalibrationIsRefused) {
  Dataset d;
  std::string err;
  EXPECT_FALSE(ReadDataset("/nonexistent-hpe-dataset", &d, &err));
  EXPECT_NE(err.find("/nonexistent-hpe-dataset/frames.csv"), std::string::npos) << err;
}

TEST(Dataset, OnTrueHeadIsTheGroundTruthMasksBoundingBox) {
  io::Image m;
  m.width = 8;
  m.height = 6;
  m.channels = 1;
  m.pixels.assign(48, 0);
  m.pixels[1 * 8 + 3] = 255;  // (3, 1)
  m.pixels[4 * 8 + 5] = 200;  // (5, 4)
  m.pixels[2 * 8 + 1] = 127;  // below 128: not head
  FrameRecord f;
  f.mask = testing::TempDir() + "/hpe_mask_" + std::to_string(::getpid()) + ".pgm";
  std::string err;
  ASSERT_TRUE(io::WritePnm(f.mask, m, &err)) << err;
  bool on = false;
  ASSERT_TRUE(OnTrueHead(f, 8, 6, 4, 3, &on, &err)) << err;
  EXPECT_TRUE(on);
  ASSERT_TRUE(OnTrueHead(f, 8, 6, 3, 1, &on, &err));
  EXPECT_TRUE(on);
  ASSERT_TRUE(OnTrueHead(f, 8, 6, 2, 3, &on, &err));  // left of the box
  EXPECT_FALSE(on);
  ASSERT_TRUE(OnTrueHead(f, 8, 6, 4, 5, &on, &err));  // below it
  EXPECT_FALSE(on);
  EXPECT_FALSE(OnTrueHead(f, 16, 12, 4, 3, &on, &err));
  EXPECT_NE(err.find("is not 16x12"), std::string::npos) << err;
  m.pixels.assign(48, 0);
  ASSERT_TRUE(io::WritePnm(f.mask, m, &err));
  ASSERT_TRUE(OnTrueHead(f, 8, 6, 4, 3, &on, &err));  // an empty mask: nowhere is the head
  EXPECT_FALSE(on);
  ::unlink(f.mask.c_str());
  f.mask.clear();
  EXPECT_FALSE(OnTrueHead(f, 8, 6, 4, 3, &on, &err));
  EXPECT_NE(err.find("no ground-truth mask"), std::string::npos) << err;
}

}  // namespace
}  // namespace hpe::dataset
