#!/usr/bin/env bash
# Creates an SROS2 keystore for the formation with openssl alone (there is
# no ros2cli here), laid out and written as `ros2 security create_keystore`
# and `create_enclave` do, with permissions as `create_permission` writes
# them from a policy:
#
#   KEYSTORE/public/{ca,identity_ca,permissions_ca}.cert.pem
#   KEYSTORE/private/{ca,identity_ca,permissions_ca}.key.pem
#   KEYSTORE/enclaves/governance.{xml,p7s}
#   KEYSTORE/enclaves/<enclave>/{cert,key}.pem, permissions.{xml,p7s} and
#     links to identity_ca.cert.pem, permissions_ca.cert.pem, governance.p7s
#
# One ECDSA P-256 CA ("sros2CA") is both the identity and the permissions
# CA, as sros2 makes it. The governance is sros2's default: every topic's
# data and metadata encrypted, discovery and liveliness encrypted, every
# RTPS message signed, no unauthenticated participant, join and read/write
# access control on. The enclaves:
#
#   /formation_drag/node           the node: reads every aircraft's pose,
#                                  odometry and altitude, publishes the advice
#                                  and its other outputs, serves parameters
#   /formation_drag/aircraft/<id>  aircraft <id>: publishes only <id>/pose
#                                  and <id>/altitude
#   /formation_drag/sim            `formation-drag sim`: every aircraft's
#                                  pose and altitude, and /clock
#   /formation_drag/echo           `formation-drag echo`: reads the advice
#
# Usage: make_keystore.sh KEYSTORE [ID ...]
#   IDs: the formation's aircraft (default: the node's default aircraft_ids,
#   lead left1 right1 left2 right2). ROS_DOMAIN_ID (default 0) is the domain
#   the governance and permissions allow, as for sros2. An existing KEYSTORE
#   is refused: a new CA would orphan the enclaves signed by the old one.
set -euo pipefail

usage() {
    echo "usage: $0 KEYSTORE [ID ...]" >&2
    exit 2
}
[ $# -ge 1 ] || usage
keystore=$1
shift
ids=("$@")
[ ${#ids[@]} -gt 0 ] || ids=(lead left1 right1 left2 right2)
domain=${ROS_DOMAIN_ID:-0}
command -v openssl >/dev/null || {
    echo "make_keystore.sh: openssl is not installed (apt-get install openssl)" >&2
    exit 1
}
[[ $domain =~ ^[0-9]+$ ]] || {
    echo "make_keystore.sh: ROS_DOMAIN_ID \`$domain\` is not a domain id" >&2
    exit 2
}
for id in "${ids[@]}"; do
    [[ $id =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]] || {
        echo "make_keystore.sh: \`$id\` is not an aircraft id (a ROS name token)" >&2
        exit 2
    }
done
if [ -e "$keystore" ] && [ -n "$(ls -A "$keystore")" ]; then
    echo "make_keystore.sh: $keystore exists and is not empty: not overwriting it" >&2
    exit 1
fi
days=3650
node=formation_drag_node

# Runs openssl quietly (it reports key generation on stderr), showing its
# output only when it fails.
ossl() {
    local out
    out=$(openssl "$@" 2>&1) || {
        echo "make_keystore.sh: openssl $1 failed: $out" >&2
        return 1
    }
}

mkdir -p "$keystore"/{public,private,enclaves}
cd "$keystore"

# The CA, as sros2's _create_ca_key_cert: P-256, CA:TRUE with path length 1
# (critical), SHA-256, ten years; the identity and permissions CAs are links
# to it.
ossl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -keyout private/ca.key.pem -out public/ca.cert.pem -days "$days" -subj /CN=sros2CA \
    -addext basicConstraints=critical,CA:TRUE,pathlen:1
for role in identity_ca permissions_ca; do
    ln -s ca.cert.pem "public/$role.cert.pem"
    ln -s ca.key.pem "private/$role.key.pem"
done

# S/MIME clear-signed by the permissions CA, with text/plain headers, as
# sros2's create_smime_signed_file (PKCS7 Text + DetachedSignature).
sign() {
    ossl smime -sign -text -md sha256 -in "$1" -out "$2" \
        -signer public/permissions_ca.cert.pem -inkey private/permissions_ca.key.pem
}

cat >enclaves/governance.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>$domain</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign enclaves/governance.xml enclaves/governance.p7s

# `<topic>` lines, one per DDS topic name argument, sorted and unique (as
# sros2's permissions.xsl sorts and prunes them).
topics() {
    printf '%s\n' "$@" | sort -u | sed 's|.*|            <topic>&</topic>|'
}

# What every ros2-client node publishes and reads: rosout, parameter
# events, /clock, and the graph's ros_discovery_info (which sros2 grants in
# an allow rule of its own, for the DDS RMWs that have it; one rule here).
common_pub=(rt/rosout rt/parameter_events ros_discovery_info)
common_sub=(rt/parameter_events rt/clock ros_discovery_info)

# enclave PATH PUBLISH... -- SUBSCRIBE...: the enclave's key, certificate
# (CN = its path, signed by the identity CA), links, and permissions.
enclave() {
    local path=$1
    shift
    local pub=() sub=()
    while [ $# -gt 0 ] && [ "$1" != -- ]; do
        pub+=("$1")
        shift
    done
    [ $# -gt 0 ] && shift
    sub=("$@")
    local dir="enclaves${path}"
    local up
    up=$(printf '%s' "${path#/}" | sed 's|[^/]*|..|g')
    mkdir -p "$dir"
    ln -s "$up/../public/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
    ln -s "$up/../public/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
    ln -s "$up/governance.p7s" "$dir/governance.p7s"
    # The subject's slashes escaped: -subj splits on the others.
    ossl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes \
        -keyout "$dir/key.pem" -out "$dir/req.pem" -subj "/CN=${path//\//\\/}"
    ossl x509 -req -in "$dir/req.pem" -CA public/identity_ca.cert.pem -CAkey private/identity_ca.key.pem \
        -set_serial "0x$(openssl rand -hex 16)" -days "$days" -sha256 -out "$dir/cert.pem" \
        -extfile <(echo basicConstraints=CA:FALSE)
    rm "$dir/req.pem"
    local not_before not_after
    not_before=$(date -u -d "$(openssl x509 -in "$dir/cert.pem" -noout -startdate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)
    not_after=$(date -u -d "$(openssl x509 -in "$dir/cert.pem" -noout -enddate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)
    cat >"$dir/permissions.xml" <<EOF
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$path">
      <subject_name>CN=$path</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id>$domain</id>
        </domains>
        <publish>
          <topics>
$(topics "${pub[@]}" "${common_pub[@]}")
          </topics>
        </publish>
        <subscribe>
          <topics>
$(topics "${sub[@]}" "${common_sub[@]}")
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
    sign "$dir/permissions.xml" "$dir/permissions.p7s"
}

inputs=() outputs=() sim=()
for id in "${ids[@]}"; do
    inputs+=("rt/$id/pose" "rt/$id/odom" "rt/$id/altitude")
    outputs+=("rt/$id/drag_ratio" "rt/$id/recommended_offset" "rt/$id/formation_setpoint")
    sim+=("rt/$id/pose" "rt/$id/altitude")
done
# The parameter services, and a managed node's lifecycle services.
services=(describe_parameters get_parameter_types get_parameters list_parameters set_parameters set_parameters_atomically
    change_state get_state get_available_states get_available_transitions)
requests=() replies=()
for s in "${services[@]}"; do
    requests+=("rq/$node/${s}Request")
    replies+=("rr/$node/${s}Reply")
done

enclave /formation_drag/node rt/drag_advice rt/drag_markers rt/diagnostics rt/tf "rt/$node/transition_event" \
    "${outputs[@]}" "${replies[@]}" -- "${inputs[@]}" rt/tf rt/tf_static "${requests[@]}"
for id in "${ids[@]}"; do
    enclave "/formation_drag/aircraft/$id" "rt/$id/pose" "rt/$id/altitude" --
done
enclave /formation_drag/sim "${sim[@]}" rt/clock --
enclave /formation_drag/echo -- rt/drag_advice
echo "make_keystore.sh: keystore $keystore: enclaves /formation_drag/{node,sim,echo} and /formation_drag/aircraft/{$(
    IFS=,
    echo "${ids[*]}"
)} on domain $domain"
