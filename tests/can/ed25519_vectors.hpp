// Test data shared by the Ed25519 tests (tests/can/ed25519_*_test.cpp): the RFC 8032 7.1
// vectors TEST 1, 2, 3 and TEST 1024 (secret seed, public key, message, signature, as
// printed in the RFC), and the encodings of the 8 points of small order (the torsion
// subgroup: orders 1, 2, 4, 4, 8, 8, 8, 8). The libsodium test checks that these are what
// they claim to be (seed -> key, sign -> signature, [order]P = identity).
#pragma once

#include <cstdint>
#include <cstdio>
#include <ostream>
#include <vector>

#include "firmware/canopen/ed25519.hpp"

namespace walkreach::canopen {

inline std::vector<std::uint8_t> hex(const char* s) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; s[i] && s[i + 1]; i += 2) {
    unsigned v = 0;
    std::sscanf(s + i, "%2x", &v);
    out.push_back(static_cast<std::uint8_t>(v));
  }
  return out;
}

// gtest prints the stable names.
inline void PrintTo(VerifyStatus s, std::ostream* os) { *os << name(s); }
inline void PrintTo(PointStatus s, std::ostream* os) { *os << name(s); }

struct Rfc8032Vector {
  const char* test;
  const char* secret;     // 32-byte seed
  const char* public_key;
  const char* message;
  const char* signature;
};

inline const Rfc8032Vector kRfc8032[4] = {
    {"TEST 1", "9d61b19deffd5a60ba844af492ec2cc44449c5697b326919703bac031cae7f60",
     "d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a", "",
     "e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bacc61e39701cf9b46bd25bf5f0595bbe24655141438e7a100b"},
    {"TEST 2", "4ccd089b28ff96da9db6c346ec114e0f5b8a319f35aba624da8cf6ed4fb8a6fb",
     "3d4017c3e843895a92b70aa74d1b7ebc9c982ccf2ec4968cc0cd55f12af4660c", "72",
     "92a009a9f0d4cab8720e820b5f642540a2b27b5416503f8fb3762223ebdb69da085ac1e43e15996e458f3613d0f11d8c387b2eaeb4302aeeb00d291612bb0c00"},
    {"TEST 3", "c5aa8df43f9f837bedb7442f31dcb7b166d38535076f094b85ce3a2e0b4458f7",
     "fc51cd8e6218a1a38da47ed00230f0580816ed13ba3303ac5deb911548908025", "af82",
     "6291d657deec24024827e69c3abe01a30ce548a284743a445e3680d7db5ac3ac18ff9b538d16f290ae67f760984dc6594a7c15e9716ed28dc027beceea1ec40a"},
    {"TEST 1024", "f5e5767cf153319517630f226876b86c8160cc583bc013744c6bf255f5cc0ee5",
     "278117fc144c72340f67d0f2316e8386ceffbf2b2428c9c51fef7c597f1d426e",
     "08b8b2b733424243760fe426a4b54908632110a66c2f6591eabd3345e3e4eb98fa6e264bf09efe12ee50f8f54e9f77b1e355f6c50544e23f"
     "b1433ddf73be84d879de7c0046dc4996d9e773f4bc9efe5738829adb26c81b37c93a1b270b20329d658675fc6ea534e0810a4432826bf58c"
     "941efb65d57a338bbd2e26640f89ffbc1a858efcb8550ee3a5e1998bd177e93a7363c344fe6b199ee5d02e82d522c4feba15452f80288a82"
     "1a579116ec6dad2b3b310da903401aa62100ab5d1a36553e06203b33890cc9b832f79ef80560ccb9a39ce767967ed628c6ad573cb116dbef"
     "efd75499da96bd68a8a97b928a8bbc103b6621fcde2beca1231d206be6cd9ec7aff6f6c94fcd7204ed3455c68c83f4a41da4af2b74ef5c53"
     "f1d8ac70bdcb7ed185ce81bd84359d44254d95629e9855a94a7c1958d1f8ada5d0532ed8a5aa3fb2d17ba70eb6248e594e1a2297acbbb39d"
     "502f1a8c6eb6f1ce22b3de1a1f40cc24554119a831a9aad6079cad88425de6bde1a9187ebb6092cf67bf2b13fd65f27088d78b7e883c8759"
     "d2c4f5c65adb7553878ad575f9fad878e80a0c9ba63bcbcc2732e69485bbc9c90bfbd62481d9089beccf80cfe2df16a2cf65bd92dd597b07"
     "07e0917af48bbb75fed413d238f5555a7a569d80c3414a8d0859dc65a46128bab27af87a71314f318c782b23ebfe808b82b0ce26401d2e22"
     "f04d83d1255dc51addd3b75a2b1ae0784504df543af8969be3ea7082ff7fc9888c144da2af58429ec96031dbcad3dad9af0dcbaaaf268cb8"
     "fcffead94f3c7ca495e056a9b47acdb751fb73e666c6c655ade8297297d07ad1ba5e43f1bca32301651339e22904cc8c42f58c30c04aafdb"
     "038dda0847dd988dcda6f3bfd15c4b4c4525004aa06eeff8ca61783aacec57fb3d1f92b0fe2fd1a85f6724517b65e614ad6808d6f6ee34df"
     "f7310fdc82aebfd904b01e1dc54b2927094b2db68d6f903b68401adebf5a7e08d78ff4ef5d63653a65040cf9bfd4aca7984a74d371459867"
     "80fc0b16ac451649de6188a7dbdf191f64b5fc5e2ab47b57f7f7276cd419c17a3ca8e1b939ae49e488acba6b965610b5480109c8b17b80e1"
     "b7b750dfc7598d5d5011fd2dcc5600a32ef5b52a1ecc820e308aa342721aac0943bf6686b64b2579376504ccc493d97e6aed3fb0f9cd71a4"
     "3dd497f01f17c0e2cb3797aa2a2f256656168e6c496afc5fb93246f6b1116398a346f1a641f3b041e989f7914f90cc2c7fff357876e506b5"
     "0d334ba77c225bc307ba537152f3f1610e4eafe595f6d9d90d11faa933a15ef1369546868a7f3a45a96768d40fd9d03412c091c6315cf4fd"
     "e7cb68606937380db2eaaa707b4c4185c32eddcdd306705e4dc1ffc872eeee475a64dfac86aba41c0618983f8741c5ef68d3a101e8a3b8ca"
     "c60c905c15fc910840b94c00a0b9d0",
     "0aab4c900501b3e24d7cdf4663326a3a87df5e4843b2cbdb67cbf6e460fec350aa5371b1508f9f4528ecea23c436d94b5e8fcd4f681e30a6ac00a9704a188a03"},
};

struct SmallOrderPoint {
  const char* encoding;
  int order;
};

// (x, y) with y = 1 (identity), y = -1, y = 0 (x = +-sqrt(-1)) and y = +-y8, the y of the
// points of order 8; the top bit is the sign of x.
inline const SmallOrderPoint kSmallOrder[8] = {
    {"0100000000000000000000000000000000000000000000000000000000000000", 1},
    {"ecffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff7f", 2},
    {"0000000000000000000000000000000000000000000000000000000000000000", 4},
    {"0000000000000000000000000000000000000000000000000000000000000080", 4},
    {"26e8958fc2b227b045c3f489f2ef98f0d5dfac05d3c63339b13802886d53fc05", 8},
    {"26e8958fc2b227b045c3f489f2ef98f0d5dfac05d3c63339b13802886d53fc85", 8},
    {"c7176a703d4dd84fba3c0b760d10670f2a2053fa2c39ccc64ec7fd7792ac037a", 8},
    {"c7176a703d4dd84fba3c0b760d10670f2a2053fa2c39ccc64ec7fd7792ac03fa", 8},
};

// The base point B (y = 4/5, x even) and a few encodings with y >= p or x = 0 and the
// sign bit set, none of them canonical. y = 3 is on the curve and of large order, y = 2
// is not on the curve (-x^2 + y^2 = 1 + d x^2 y^2 has no x).
inline constexpr const char* kBasePoint = "5866666666666666666666666666666666666666666666666666666666666666";
inline constexpr const char* kY3 = "0300000000000000000000000000000000000000000000000000000000000000";
inline constexpr const char* kY2 = "0200000000000000000000000000000000000000000000000000000000000000";
inline constexpr const char* kYp = "edffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff7f";        // y = p (= 0)
inline constexpr const char* kYp1 = "eeffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff7f";       // y = p + 1 (= 1)
inline constexpr const char* kYp3 = "f0ffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff7f";       // y = p + 3 (= 3)
inline constexpr const char* kYmax = "ffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff7f";      // y = 2^255 - 1
inline constexpr const char* kIdentitySigned = "0100000000000000000000000000000000000000000000000000000000000080";  // x = 0, sign 1
inline constexpr const char* kMinusOneSigned = "ecffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff";  // (0, -1), sign 1

inline VerifyStatus verify(const std::vector<std::uint8_t>& pk, const std::vector<std::uint8_t>& sig,
                           const std::vector<std::uint8_t>& m) {
  Ed25519Verifier v;
  v.begin(pk.data(), sig.data(), m.data(), m.size());
  return v.run();
}

}  // namespace walkreach::canopen
