// OpenWriter / OpenReader: create one typed endpoint (typed_topic.h) into a role's member, returning its Status, so
// that a role opens its endpoints in one list instead of one create-check-move block each.
#pragma once

#include <memory>
#include <string>

#include "common/dds/typed_topic.h"
#include "common/util/status.h"

namespace lcerl::dds {

template <typename Msg>
Status OpenWriter(Participant& participant, TopicId topic, std::unique_ptr<TopicWriter<Msg>>* member) {
  auto made = TopicWriter<Msg>::Create(participant, topic);
  if (!made.ok()) return made.status();
  *member = std::move(*made);
  return Status::OK();
}

template <typename Msg>
Status OpenReader(Participant& participant, TopicId topic, const std::string& run_id,
                  typename TopicReader<Msg>::Callback on_sample, std::unique_ptr<TopicReader<Msg>>* member) {
  auto made = TopicReader<Msg>::Create(participant, topic, run_id, std::move(on_sample));
  if (!made.ok()) return made.status();
  *member = std::move(*made);
  return Status::OK();
}

}  // namespace lcerl::dds
