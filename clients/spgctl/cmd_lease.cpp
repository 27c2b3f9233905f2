// lease acquire | retain ID | return ID | take: the control lease (docs/security.md).
#include "app.hpp"
#include "format.hpp"
#include "output.hpp"

namespace spg::ctl {

namespace {

void print_lease(std::ostream& out, const v1::Lease& l) {
  Fields f;
  f.add("lease_id", l.id());
  f.add("holder", l.holder());
  f.add("expires", time_text(l.expire_time()));
  f.add("timeout_ms", std::to_string(l.timeout_ms()));
  f.print(out);
}

}  // namespace

void add_lease_commands(CLI::App& app, Context& ctx) {
  auto* lease = app.add_subcommand("lease", "the control lease: acquire, retain, return, take");
  lease->require_subcommand(1);
  lease->add_subcommand("acquire", "a new lease for this identity (refused while held)")
      ->callback([&ctx] {
        const auto l = ctx.client().acquire_lease();
        ctx.print(l, [&] { print_lease(ctx.out, l); });
      });
  auto id = std::make_shared<std::string>();
  auto* retain = lease->add_subcommand("retain", "extend the lease ID by its timeout");
  retain->add_option("id", *id, "lease id")->required();
  retain->callback([&ctx, id] {
    const auto l = ctx.client().retain_lease(*id);
    ctx.print(l, [&] { print_lease(ctx.out, l); });
  });
  auto* give = lease->add_subcommand("return", "give the lease ID back");
  give->add_option("id", *id, "lease id")->required();
  give->callback([&ctx, id] {
    ctx.client().return_lease(*id);
    if (!ctx.global.json) ctx.out << "returned\n";
  });
  lease->add_subcommand("take", "admin: a new lease for this identity, whoever held it")
      ->callback([&ctx] {
        const auto r = ctx.client().take_lease();
        ctx.print(r, [&] {
          print_lease(ctx.out, r.lease());
          ctx.out << "previous holder: "
                  << (r.previous_holder().empty() ? "nobody" : r.previous_holder()) << '\n';
        });
      });
}

}  // namespace spg::ctl
