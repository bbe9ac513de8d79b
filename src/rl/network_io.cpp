#include "parkbench/rl/network_io.hpp"

#include <array>
#include <cstring>

#include "parkbench/core/byte_stream.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"

namespace parkbench::rl {

namespace {
constexpr char kMagic[8] = {'P', 'B', 'N', 'E', 'T', '\0', '\0', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kConfigFields = 15;

std::array<std::int32_t, kConfigFields> config_fields(const NetworkConfig& c) {
  return {c.ego_dim,
          c.max_points,
          c.point_dim,
          c.embed_dim,
          c.num_heads,
          c.point_hidden,
          c.ego_hidden,
          c.trunk_hidden,
          c.trunk_layers,
          c.action_heads,
          c.action_choices,
          c.shared_trunk ? 1 : 0,
          c.layer_norm ? 1 : 0,
          static_cast<std::int32_t>(c.encoder_activation),
          static_cast<std::int32_t>(c.trunk_activation)};
}

NetworkConfig config_from_fields(const std::array<std::int32_t, kConfigFields>& f) {
  NetworkConfig c;
  c.ego_dim = f[0];
  c.max_points = f[1];
  c.point_dim = f[2];
  c.embed_dim = f[3];
  c.num_heads = f[4];
  c.point_hidden = f[5];
  c.ego_hidden = f[6];
  c.trunk_hidden = f[7];
  c.trunk_layers = f[8];
  c.action_heads = f[9];
  c.action_choices = f[10];
  c.shared_trunk = f[11] != 0;
  c.layer_norm = f[12] != 0;
  c.encoder_activation = static_cast<Activation>(f[13]);
  c.trunk_activation = static_cast<Activation>(f[14]);
  return c;
}

struct Header {
  NetworkConfig config;
  std::uint64_t count{0};
  std::uint64_t checksum{0};
};

Header read_header(ByteReader& r) {
  const std::string& context = r.context();
  r.expect_magic(kMagic, "a parkbench network");
  r.expect_version(kVersion, "network format");
  std::array<std::int32_t, kConfigFields> fields{};
  for (auto& field : fields) field = r.get<std::int32_t>("network config");
  Header header;
  header.config = config_from_fields(fields);
  try {
    header.config.validate();
  } catch (const Error& e) {
    throw Error(context + ": invalid stored network config: " + e.what());
  }
  header.count = r.get<std::uint64_t>("parameter count");
  header.checksum = r.get<std::uint64_t>("checksum");
  // Before any network is built: the count must be the config's and the file must hold it.
  const std::uint64_t expected = parameter_count(header.config);
  if (header.count != expected)
    throw Error(context + ": stores " + std::to_string(header.count) +
                " parameters, its network config has " + std::to_string(expected));
  const std::uint64_t bytes = header.count * sizeof(float);
  if (r.remaining() != bytes)
    throw Error(context + ": parameter payload is " + std::to_string(r.remaining()) +
                " bytes, expected " + std::to_string(bytes) +
                (r.remaining() < bytes ? " (truncated)" : " (trailing bytes)"));
  return header;
}

void read_payload(ByteReader& r, const Header& header, Vec<float>& values) {
  const std::string& context = r.context();
  if (header.count != static_cast<std::uint64_t>(values.size()))
    throw Error(context + ": stores " + std::to_string(header.count) +
                " parameters, the network has " + std::to_string(values.size()));
  const std::size_t bytes = static_cast<std::size_t>(header.count) * sizeof(float);
  if (r.remaining() != bytes)
    throw Error(context + ": parameter payload is " + std::to_string(r.remaining()) +
                " bytes, expected " + std::to_string(bytes) +
                (r.remaining() < bytes ? " (truncated)" : " (trailing bytes)"));
  if (fnv1a(r.current(), bytes) != header.checksum)
    throw Error(context + ": checksum mismatch (corrupt parameters)");
  r.get_bytes(values.data(), bytes, "parameters");
}
}  // namespace

std::uint64_t parameter_count(const NetworkConfig& c) {
  // The layers PolicyNetwork's constructor registers, in 64 bits (validate()'s limits allow
  // 64 layers of 4096 x 4096, past the range of int).
  auto linear = [](std::uint64_t in, std::uint64_t out) { return in * out + out; };
  auto width = [](int n) { return static_cast<std::uint64_t>(n < 0 ? 0 : n); };
  std::uint64_t n = 0;
  const std::uint64_t embed = width(c.embed_dim);
  if (c.has_points())
    n += linear(width(c.point_dim), width(c.point_hidden)) + linear(width(c.point_hidden), embed) +
         linear(width(c.ego_dim), width(c.ego_hidden)) + linear(width(c.ego_hidden), embed) +
         4 * linear(embed, embed);  // attention q, k, v, out
  const std::uint64_t features = width(c.feature_dim());
  if (c.layer_norm) n += 2 * features;
  const std::uint64_t layers = width(c.trunk_layers), hidden = width(c.trunk_hidden);
  const std::uint64_t trunk =
      layers == 0 ? 0 : linear(features, hidden) + (layers - 1) * linear(hidden, hidden);
  const std::uint64_t trunk_out = layers == 0 ? features : hidden;
  n += (c.shared_trunk ? 1 : 2) * trunk;
  n += linear(trunk_out, width(c.logits_size())) + linear(trunk_out, 1);
  return n;
}

std::string serialize_network(const PolicyNetwork& network) {
  ByteWriter w;
  w.put_bytes(kMagic, sizeof(kMagic));
  w.put(kVersion);
  for (const std::int32_t field : config_fields(network.config())) w.put(field);
  const Vec<float>& values = network.parameters();
  const std::size_t bytes = static_cast<std::size_t>(values.size()) * sizeof(float);
  w.put(static_cast<std::uint64_t>(values.size()));
  w.put(fnv1a(values.data(), bytes));
  w.put_bytes(values.data(), bytes);
  return w.take();
}

NetworkConfig read_network_config(std::string_view bytes, const std::string& context) {
  ByteReader r(bytes, context);
  return read_header(r).config;
}

PolicyNetwork deserialize_network(std::string_view bytes, const std::string& context) {
  ByteReader r(bytes, context);
  const Header header = read_header(r);
  PolicyNetwork network(header.config, WeightsFollow{});  // the payload sets every parameter
  read_payload(r, header, network.parameters());
  return network;
}

void load_parameters(PolicyNetwork& network, std::string_view bytes, const std::string& context) {
  ByteReader r(bytes, context);
  const Header header = read_header(r);
  if (header.config != network.config())
    throw Error(context + ": stored network architecture differs from this network's");
  Vec<float> values(network.parameters().size());
  read_payload(r, header, values);  // into a copy, so a failure leaves the network untouched
  network.parameters() = values;
}

void save_network(const std::filesystem::path& path, const PolicyNetwork& network) {
  io::write_file_atomically(path, serialize_network(network));
}

PolicyNetwork load_network(const std::filesystem::path& path) {
  return deserialize_network(io::read_file(path), path.string());
}

}  // namespace parkbench::rl
