// JSON for summary.json and the study outputs: nlohmann-json's ordered
// document (keys keep their insertion order, non-finite numbers are written
// as null), and a node handle that stays valid while the document grows.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /// A JSON value whose object keys keep their insertion order.
  using Json = nlohmann::ordered_json;

  /**
   * @brief A place in a JSON document, named by its path from the root.
   *
   * Every operation finds the place again from the root, so a node stays
   * valid while the document grows (a reference into an ordered object
   * would not: its members live in a vector, and adding a key may move
   * them). Missing objects on the way are created.
   */
  class JsonNode
  {
  public:
    explicit JsonNode(Json &root)
        : root_(&root)
    {
    }
    JsonNode(Json &root, Json::json_pointer path)
        : root_(&root)
        , path_(std::move(path))
    {
    }

    /// The member `key` of the object here.
    JsonNode
    operator[](const std::string &key) const
    {
      return JsonNode(*root_, path_ / key);
    }

    /// Sets (or replaces) the member `key`; returns its node.
    JsonNode
    set(const std::string &key, Json value) const
    {
      get()[key] = std::move(value);
      return (*this)[key];
    }

    /// Replaces the value here.
    void
    assign(Json value) const
    {
      get() = std::move(value);
    }

    /// Appends to the array here (made an array if null); returns the new
    /// element's node.
    JsonNode
    push(Json value) const
    {
      Json &a = get();
      a.push_back(std::move(value));
      return JsonNode(*root_, path_ / (a.size() - 1));
    }

    /// The value now (the reference is valid until the document grows).
    Json &
    get() const
    {
      return (*root_)[path_];
    }

  private:
    Json              *root_;
    Json::json_pointer path_;
  };

  /// The document as CBOR (exact doubles; run checkpoints).
  inline std::vector<std::uint8_t>
  to_bytes(const Json &j)
  {
    return Json::to_cbor(j);
  }

  inline Json
  from_bytes(const std::vector<std::uint8_t> &bytes)
  {
    return Json::from_cbor(bytes);
  }
} // namespace rockfill::cases
