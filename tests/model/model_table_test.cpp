// The model table: URDF -> table -> firmware Model round trip against urdfdom's own reading
// of the URDF; the HRP-2 checks (mass, waist height, CoM height); and every bad input of
// docs/model.md, each refused with a message naming it.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "firmware/model/hrp2_robot.hpp"
#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/model_table.hpp"
#include "firmware/tables/table.hpp"
#include "host/model/urdf_model.hpp"
#include "tests/model/hrp2_fixture.hpp"

namespace walkreach::model::test {
namespace {

std::string hrp2_text() {
  std::ifstream in(hrp2_urdf_path());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The error message of parsing `xml`, or "" if it parsed.
std::string urdf_error(const std::string& xml) {
  try {
    host::parse_urdf_string(xml, "test.urdf");
  } catch (const host::UrdfError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    return message;
  }
  return "";
}

TEST(ModelTable, round_trip_reproduces_the_urdf_as_urdfdom_reads_it) {
  const Model& m = hrp2_model();
  const auto urdf = urdf::parseURDFFile(hrp2_urdf_path());
  ASSERT_TRUE(urdf);
  ASSERT_EQ(m.n_joints, 30);
  ASSERT_EQ(m.n_bodies, 31);
  EXPECT_STREQ(m.body_name[0], urdf->getRoot()->name.c_str());
  double mass = 0.0;
  for (const auto& [name, link] : urdf->links_)
    if (link->inertial) mass += link->inertial->mass;
  EXPECT_NEAR(m.total_mass, mass, 1e-12);
  for (int i = 1; i < m.n_bodies; ++i) {
    const auto joint = urdf->getJoint(m.joint_name[i]);
    ASSERT_TRUE(joint) << m.joint_name[i];
    EXPECT_EQ(joint->child_link_name, m.body_name[i]);
    EXPECT_EQ(urdf->getJoint(m.joint_name[i])->parent_link_name, m.body_name[m.parent[i]]);
    const auto& o = joint->parent_to_joint_origin_transform;
    EXPECT_EQ(m.placement_translation[i], Vector3(o.position.x, o.position.y, o.position.z));
    EXPECT_TRUE(m.placement_rotation_identity[i]);
    EXPECT_EQ(m.joint_axis[i], Vector3(joint->axis.x, joint->axis.y, joint->axis.z));
    EXPECT_EQ(m.lower_limit[i - 1], joint->limits->lower);
    EXPECT_EQ(m.upper_limit[i - 1], joint->limits->upper);
    EXPECT_EQ(m.velocity_limit[i - 1], joint->limits->velocity);
    EXPECT_EQ(m.effort_limit[i - 1], joint->limits->effort);
    const auto& in = *urdf->getLink(m.body_name[i])->inertial;
    EXPECT_EQ(m.mass[i], in.mass);
    EXPECT_EQ(m.com[i], Vector3(in.origin.position.x, in.origin.position.y, in.origin.position.z));
    EXPECT_EQ(m.inertia_com[i](0, 0), in.ixx);
    EXPECT_EQ(m.inertia_com[i](1, 1), in.iyy);
    EXPECT_EQ(m.inertia_com[i](2, 2), in.izz);
    EXPECT_EQ(m.inertia_com[i](0, 2), in.ixz);
  }
  // Every fixed link is a frame on its body at the joint origin.
  int fixed = 0;
  for (const auto& [name, joint] : urdf->joints_) {
    if (joint->type != urdf::Joint::FIXED) continue;
    ++fixed;
    const int f = find_frame(m, joint->child_link_name.c_str());
    ASSERT_GE(f, 0) << joint->child_link_name;
    EXPECT_STREQ(m.body_name[m.frame_body[f]], joint->parent_link_name.c_str());
    const auto& p = joint->parent_to_joint_origin_transform.position;
    EXPECT_EQ(m.frame_translation[f], Vector3(p.x, p.y, p.z));
  }
  EXPECT_EQ(m.n_frames, m.n_bodies + fixed);
  // Joint order and half-sitting as the controller's copy (firmware/model/hrp2_robot.hpp).
  const char* order[] = {"RLEG_JOINT0", "LLEG_JOINT0", "CHEST_JOINT0", "HEAD_JOINT0", "RARM_JOINT0", "LARM_JOINT0"};
  const int first[] = {0, 6, 12, 14, 16, 23};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(find_joint(m, order[k]), first[k]) << order[k];
  for (int j = 0; j < model::kHrp2JointCount; ++j) EXPECT_EQ(m.half_sitting[7 + j], model::kHrp2HalfSitting[j]) << j;
  // the robot file's joint names are the model table's, in its order
  for (int j = 0; j < model::kHrp2JointCount; ++j)
    EXPECT_EQ(find_joint(m, model::kHrp2JointNames[j]), j) << model::kHrp2JointNames[j];
}

TEST(ModelTable, hrp2_mass_waist_height_and_com_height_in_half_sitting) {
  const Model& m = hrp2_model();
  auto data = std::make_unique<Data>();
  EXPECT_NEAR(m.total_mass, 58.0, 1.0);
  const Vector3 com = center_of_mass(m, *data, m.half_sitting);
  update_frame_placements(m, *data);
  for (const char* sole : {"RLEG_SOLE", "LLEG_SOLE"}) {
    const int f = find_frame(m, sole);
    ASSERT_GE(f, 0);
    EXPECT_NEAR(data->opf[f].z(), 0.0, 1e-6) << sole << " on the ground";
    EXPECT_LE((data->oRf[f] - Matrix3::Identity()).cwiseAbs().maxCoeff(), 1e-9) << sole << " flat";
  }
  const double waist = data->op[0].z();
  EXPECT_NEAR(waist, 0.6487, 0.005);
  // The CoM lies above the support polygon (between the soles, within the sole length).
  EXPECT_LT(std::fabs(com.x() - data->opf[find_frame(m, "RLEG_SOLE")].x()), 0.2172 / 2);
  EXPECT_NEAR(com.y(), 0.0, 1e-9);
  std::printf("HRP-2 approx: mass %.4f kg, waist height %.6f m, CoM (%.4f, %.4f, %.4f) m in half-sitting\n",
              m.total_mass, waist, com.x(), com.y(), com.z());
  RecordProperty("com_height_m", std::to_string(com.z()));
}

TEST(ModelTable, loaded_model_hash_is_the_content_hash_and_changes_with_the_model) {
  const host::RobotDescription robot = host::parse_urdf_file(hrp2_urdf_path());
  const auto image = host::build_model_table(robot);
  tables::TableView view;
  ASSERT_EQ(view.parse(image.data(), image.size()), tables::TableStatus::ok);
  EXPECT_EQ(view.header().kind, tables::TableKind::model);
  EXPECT_EQ(view.header().kind_version, kModelTableVersion);
  EXPECT_EQ(view.header().model_hash, view.header().content_hash);
  host::RobotDescription heavier = robot;
  heavier.bodies[3].mass += 0.001;
  const auto other = host::build_model_table(heavier);
  tables::TableView other_view;
  ASSERT_EQ(other_view.parse(other.data(), other.size()), tables::TableStatus::ok);
  EXPECT_NE(other_view.header().model_hash, view.header().model_hash);
}

// ---- bad URDFs: one line naming the problem ----
TEST(ModelTableBadInput, missing_inertial_is_named) {
  const std::string text = hrp2_text();
  const auto begin = text.find("<link name=\"RLEG_LINK3\">");
  const auto end = text.find("</link>", begin);
  const std::string xml = text.substr(0, begin) + "<link name=\"RLEG_LINK3\">" + text.substr(end);
  const std::string e = urdf_error(xml);
  EXPECT_NE(e.find("link 'RLEG_LINK3': missing <inertial>"), std::string::npos) << e;
}

TEST(ModelTableBadInput, non_positive_mass_is_named) {
  const std::string text = hrp2_text();
  const auto at = text.find("<link name=\"LARM_LINK2\">");
  const auto mass = text.find("<mass value=\"", at);
  std::string xml = text;
  xml.replace(mass, std::string("<mass value=\"").size(), "<mass value=\"-");
  const std::string e = urdf_error(xml);
  EXPECT_NE(e.find("link 'LARM_LINK2': non-positive mass"), std::string::npos) << e;
  const auto end = text.find('"', mass + 13);
  std::string zero = text;
  zero.replace(mass + 13, end - (mass + 13), "0");
  EXPECT_NE(urdf_error(zero).find("non-positive mass"), std::string::npos);
}

TEST(ModelTableBadInput, non_positive_inertia_is_named) {
  const std::string text = hrp2_text();
  const auto at = text.find("<link name=\"HEAD_LINK1\">");
  const auto ixx = text.find("ixx=\"", at);
  std::string xml = text;
  xml.replace(ixx, 5, "ixx=\"-");
  const std::string e = urdf_error(xml);
  EXPECT_NE(e.find("link 'HEAD_LINK1': non-positive inertia"), std::string::npos) << e;
}

TEST(ModelTableBadInput, nan_is_named) {
  const std::string text = hrp2_text();
  const auto at = text.find("<link name=\"CHEST_LINK1\">");
  const auto mass = text.find("<mass value=\"", at) + 13;
  std::string xml = text;
  xml.replace(mass, text.find('"', mass) - mass, "nan");
  std::string e = urdf_error(xml);
  EXPECT_NE(e.find("link 'CHEST_LINK1'"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite: 'nan'"), std::string::npos) << e;
  // NaN in a joint origin.
  e = urdf_error(replace_once(text, "<origin xyz=\"0 0 -0.3\"", "<origin xyz=\"0 NaN -0.3\""));
  EXPECT_NE(e.find("joint 'RLEG_JOINT4'"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
}

TEST(ModelTableBadInput, unknown_joint_type_is_named) {
  const std::string xml = replace_once(hrp2_text(), "<joint name=\"RARM_JOINT3\" type=\"revolute\">",
                                       "<joint name=\"RARM_JOINT3\" type=\"hinge\">");
  const std::string e = urdf_error(xml);
  EXPECT_NE(e.find("joint 'RARM_JOINT3': unknown joint type 'hinge'"), std::string::npos) << e;
  const std::string floating = replace_once(hrp2_text(), "<joint name=\"RARM_JOINT3\" type=\"revolute\">",
                                            "<joint name=\"RARM_JOINT3\" type=\"floating\">");
  EXPECT_NE(urdf_error(floating).find("unsupported joint type 'floating'"), std::string::npos);
}

TEST(ModelTableBadInput, kinematic_loop_is_named) {
  const std::string closing =
      "<joint name=\"LOOP\" type=\"fixed\"><parent link=\"RLEG_LINK5\"/><child link=\"LLEG_LINK5\"/></joint>\n</robot>";
  std::string e = urdf_error(replace_once(hrp2_text(), "</robot>", closing));
  EXPECT_NE(e.find("kinematic loop: link 'LLEG_LINK5' is the child of joints 'LLEG_JOINT5' and 'LOOP'"),
            std::string::npos)
      << e;
  const std::string to_root =
      "<joint name=\"LOOP\" type=\"fixed\"><parent link=\"RARM_HAND\"/><child link=\"BODY\"/></joint>\n</robot>";
  e = urdf_error(replace_once(hrp2_text(), "</robot>", to_root));
  EXPECT_NE(e.find("kinematic loop"), std::string::npos) << e;
}

TEST(ModelTableBadInput, more_joints_than_the_firmware_capacity_are_refused) {
  std::ostringstream xml;
  const int n = kMaxJoints + 1;
  xml << "<robot name=\"chain\">\n";
  for (int i = 0; i <= n; ++i)
    xml << "<link name=\"L" << i << "\"><inertial><mass value=\"1\"/>"
        << "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n";
  for (int i = 0; i < n; ++i)
    xml << "<joint name=\"J" << i << "\" type=\"revolute\"><parent link=\"L" << i << "\"/><child link=\"L" << i + 1
        << "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/>"
        << "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n";
  xml << "</robot>\n";
  const std::string e = urdf_error(xml.str());
  EXPECT_NE(e.find("too many joints: 33 movable joints, the firmware capacity is 32"), std::string::npos) << e;
}

// ---- bad tables: refused by the container, then by the model loader ----
TEST(ModelTableBadInput, truncated_or_corrupted_table_is_refused) {
  const auto image = host::build_model_table(host::parse_urdf_file(hrp2_urdf_path()));
  auto truncated = image;
  truncated.resize(image.size() / 2);
  try {
    host::load_model_image(truncated, "t.model");
    FAIL() << "truncated table loaded";
  } catch (const host::UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  auto corrupted = image;
  corrupted[image.size() / 2] ^= 0x40;
  try {
    host::load_model_image(corrupted, "c.model");
    FAIL() << "corrupted table loaded";
  } catch (const host::UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("crc_mismatch"), std::string::npos) << e.what();
  }
}

TEST(ModelTableBadInput, firmware_loader_refuses_invalid_content_with_its_section) {
  const host::RobotDescription robot = host::parse_urdf_file(hrp2_urdf_path());
  struct Case {
    const char* expect;
    void (*spoil)(host::RobotDescription&);
  } cases[] = {
      {"bad_inertia in section body_inertia element 4", [](host::RobotDescription& r) { r.bodies[4].mass = -1.0; }},
      {"bad_inertia in section body_inertia element 2",
       [](host::RobotDescription& r) { r.bodies[2].inertia(1, 1) = -0.5; }},
      {"bad_axis in section joint_axis element 5", [](host::RobotDescription& r) { r.bodies[5].axis *= 2.0; }},
      {"bad_limits in section joint_limits element 6", [](host::RobotDescription& r) { r.bodies[7].velocity = 0.0; }},
      {"bad_topology in section body_parent element 3", [](host::RobotDescription& r) { r.bodies[3].parent = 3; }},
      {"bad_joint_type in section joint_type element 1",
       [](host::RobotDescription& r) { r.bodies[1].type = static_cast<JointType>(9); }},
      {"bad_configuration in section half_sitting element 10",
       [](host::RobotDescription& r) { r.half_sitting[10] = 10.0; }},
  };
  for (const Case& c : cases) {
    host::RobotDescription spoiled = robot;
    c.spoil(spoiled);
    try {
      host::load_model_image(host::build_model_table(spoiled), "x.model");
      ADD_FAILURE() << "loaded: " << c.expect;
    } catch (const host::UrdfError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace walkreach::model::test
