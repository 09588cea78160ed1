// Where the DDS participants of a process talk (no DDS headers here: clients include it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace adcc::wire {

/// The DDS Security profile (docs/service.md, "DDS Security"): authentication, access control
/// and encryption by Cyclone's plugins. Off (all paths empty) by default. Paths are files in
/// PEM (certificates, key) or S/MIME (signed governance and permissions documents) form.
struct SecuritySettings {
  /// The name this participant's permissions grant partitions for. A client's results and
  /// replies travel in partition adcc.c.<identity> (ClientPartition); the server ignores it.
  std::string identity;
  std::string identity_ca, identity_certificate, private_key;  ///< authentication
  std::string permissions_ca, governance, permissions;         ///< access control
  /// Where libdds_security_{auth,ac,crypto}.so are (Debian: not on the loader's path).
  std::string plugin_dir = "/usr/lib/x86_64-linux-gnu/libddsc0debian";
  bool enabled() const { return !identity_certificate.empty(); }
};

/// The files scripts/make-test-pki.sh writes in `dir` for `identity`: ca.pem (identity and
/// permissions CA), <identity>_cert.pem, <identity>_key.pem, governance.p7s,
/// <identity>_permissions.p7s. Throws InputError naming a missing file.
SecuritySettings SecurityFromDir(const std::string& dir, const std::string& identity);

/// The default is loopback only: 127.0.0.1, no multicast, unicast peer discovery of the
/// processes on this host. For several hosts see docs/service.md ("Beyond one host").
struct DomainSettings {
  uint32_t domain = 0;
  std::string interface = "127.0.0.1";  ///< a network interface name or address
  std::vector<std::string> peers;       ///< unicast discovery peers; empty: `interface` itself
  bool multicast = false;               ///< multicast discovery (a LAN without peer lists)
  int max_participants = 32;            ///< participants per host (ParticipantIndex auto)
  /// How soon a killed peer is noticed. Shorter fails over faster, but a process starved of
  /// CPU for longer than this (a loaded 2-core machine) is taken for dead and its requests
  /// are cancelled; 5 s is a middle ground (Cyclone's own default is 10 s).
  double lease_s = 5.0;
  /// Largest sample this process accepts off the wire (Cyclone's Internal/MaxSampleSize), so
  /// that a peer cannot make it allocate without bound; 0 = Cyclone's default (2 GiB).
  uint64_t max_sample_bytes = 0;
  /// DDS Security; off by default (then nothing below <Security> is written).
  SecuritySettings security;
  /// Extra raw Cyclone XML appended inside <Domain> (e.g. a Security profile); "" = none.
  std::string extra_xml;
};

}  // namespace adcc::wire
