#!/bin/bash
# teleop-pki: the DDS Security credentials of one site, made with openssl.
#
#   teleop-pki.sh [--dir DIR] COMMAND [options]
#
# Commands:
#   init [--site NAME] [--domain N] [--vehicle N]... [--one-ca | --two-cas]
#        [--sign-only | --encrypt-payload] [--days N]
#       The site's CA (one for identities and permissions, the default, or two), the
#       governance document, and one identity with its permissions per standard role: master,
#       slave, spy, estop, discovery-server (master, slave and estop for the vehicles given;
#       default vehicle 1). Idempotent: what exists is kept (a second init changes nothing).
#   add NAME --role ROLE [--vehicle N]... [--days N]
#       One more identity: a simulator (--role master), a vehicle (--role slave), an e-stop
#       station (--role estop) or a spy, authorised for the vehicles given.
#   renew NAME [--days N]
#       A new key and certificate for NAME (same subject, same permissions, signed again); the
#       old certificate is revoked. Other identities are not touched, except that every
#       folder gets the new revocation list.
#   revoke NAME
#       Revokes NAME's certificate, publishes the revocation list to every other identity's
#       folder and moves NAME's folder to DIR/revoked/.
#   list
#       Every identity: role, subject, vehicles, validity.
#
# DIR (default ./teleop-pki) holds ca/ (the CA keys: keep this folder offline, never on a
# vehicle), site.conf, governance.xml and one folder per identity, DIR/NAME/, with exactly
# what that participant's host needs (copy it to <sysconfdir>/teleop/security/NAME there):
#   identity_ca.pem  permissions_ca.pem  identity_crl.pem  cert.pem  key.pem
#   governance.p7s   permissions.p7s     (and permissions.xml, the signed text, for people)
# Keys are EC P-256 (ECDSA-SHA256, which PKI-DH takes), created with mode 0600.
#
# Roles (least privilege; topics are teleop/<name>, partitions vehicle_<N>):
#   master            publishes driver_controls emergency_stop platform_state health,
#                     subscribes vehicle_state ranges health
#   slave             publishes vehicle_state ranges health,
#                     subscribes driver_controls emergency_stop health
#   estop             publishes emergency_stop health, subscribes health
#   spy               subscribes to every topic in every partition, publishes nothing
#   discovery-server  joins the domain; no topic
# Governance: no unauthenticated participant joins; discovery and liveliness encrypted;
# every submessage of every topic encrypted and authenticated, the serialized data inside it
# (--sign-only: every submessage signed, the data readable on the wire; --encrypt-payload: the
# data encrypted once more on its own, end to end through any relay, at a cost per sample).
#
# Exit status: 0 done; 2 a bad command line or a refused request (the message says why); 6 a
# step failed while writing DIR (a full disk, a folder that cannot be written: the message
# names the step and the folder; what was made so far stays).
set -Eeuo pipefail
umask 077

die() { echo "teleop-pki: $*" >&2; exit 2; }
# Every step that checks its own result says why with die (2); any other failure is openssl or
# the shell failing to write the site's files.
trap 'status=$?; echo "teleop-pki: error: writing under $dir failed (line $LINENO, status $status: $BASH_COMMAND); a full disk or a folder that cannot be written?" >&2; exit 6' ERR
usage() { sed -n '2,/^set -Eeuo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//'; exit "${1:-0}"; }

# The installed copy names its release here (deploy/CMakeLists.txt writes it).
version="source tree"
dir=./teleop-pki
[[ $# -gt 0 ]] || usage 2
if [[ $1 == --version ]]; then echo "teleop-pki $version"; exit 0; fi
if [[ $1 == --dir ]]; then
  [[ $# -ge 2 ]] || die "--dir needs a folder"
  dir=$2
  shift 2
fi
[[ $# -gt 0 ]] || usage 2
command=$1
shift
[[ $command == -h || $command == --help ]] && usage 0

site="" domain="" ca_mode="" protection="" days=365 role="" name=""
vehicles=()
parse_options() {
  while [[ $# -gt 0 ]]; do
    case $1 in
      --site) site=${2:?}; shift 2 ;;
      --domain) domain=${2:?}; shift 2 ;;
      --vehicle) vehicles+=("${2:?}"); shift 2 ;;
      --one-ca) ca_mode=one; shift ;;
      --two-cas) ca_mode=two; shift ;;
      --sign-only) protection=sign; shift ;;
      --encrypt-payload) protection=encrypt-payload; shift ;;
      --days) days=${2:?}; shift 2 ;;
      --role) role=${2:?}; shift 2 ;;
      -*) die "unknown option $1" ;;
      *) [[ -z $name ]] || die "one name only ($name, $1)"; name=$1; shift ;;
    esac
  done
}
parse_options "$@"
[[ $days =~ ^[0-9]+$ && $days -gt 0 ]] || die "--days takes a positive number of days"
[[ -z $domain || ($domain =~ ^[0-9]+$ && $domain -le 232) ]] || die "--domain takes 0..232"
for v in "${vehicles[@]}"; do [[ $v =~ ^[0-9]+$ ]] || die "--vehicle takes a number ($v)"; done
[[ -z $site || $site =~ ^[A-Za-z0-9._-]+$ ]] || die "--site takes letters, digits, . _ -"
command -v openssl > /dev/null || die "openssl not found (Debian package openssl)"

ca=$dir/ca
conf=$dir/site.conf

# Reads site.conf (written by init) into site, domain, ca_mode, protection.
load_site() {
  [[ -f $conf ]] || die "$dir is not a teleop PKI (no site.conf): run init first"
  local key value
  while IFS='=' read -r key value; do
    case $key in
      site) site=$value ;; domain) domain=$value ;; ca_mode) ca_mode=$value ;;
      protection) protection=$value ;;
    esac
  done < "$conf"
}

# openssl ca wants a configuration; one per CA, in ca/.
write_ca_config() {  # NAME
  local name=$1
  cat > "$ca/$name.cnf" <<CNF
[ ca ]
default_ca = teleop_ca
[ teleop_ca ]
dir = $ca
database = \$dir/$name.index
serial = \$dir/$name.serial
crlnumber = \$dir/$name.crlnumber
new_certs_dir = \$dir/$name.issued
certificate = \$dir/$name.pem
private_key = \$dir/$name.key
default_md = sha256
default_crl_days = 3650
policy = teleop_policy
unique_subject = no
copy_extensions = none
[ teleop_policy ]
organizationName = supplied
commonName = supplied
[ identity ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
CNF
  mkdir -p "$ca/$name.issued"
  touch "$ca/$name.index"
  [[ -f $ca/$name.serial ]] || openssl rand -hex 16 > "$ca/$name.serial"
  [[ -f $ca/$name.crlnumber ]] || echo 01 > "$ca/$name.crlnumber"
}

make_ca() {  # NAME CN
  local name=$1 cn=$2
  if [[ -f $ca/$name.pem ]]; then return; fi
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca/$name.key"
  # PKI-DH refuses a CA without digitalSignature in its keyUsage, with no explanation.
  openssl req -new -x509 -sha256 -days 3650 -key "$ca/$name.key" -out "$ca/$name.pem" \
    -subj "/O=$site/CN=$cn" \
    -addext "basicConstraints=critical,CA:true" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" 2> /dev/null
  write_ca_config "$name"
  echo "made CA $ca/$name.pem (subject O=$site, CN=$cn)"
}

identity_ca() { echo identity_ca; }
permissions_ca() { [[ $ca_mode == two ]] && echo permissions_ca || echo identity_ca; }

make_crl() {  # CA
  openssl ca -config "$ca/$1.cnf" -gencrl -out "$ca/$1.crl.pem" 2> /dev/null
}

# Copies the CA certificates, the CRL and the governance into identity folder DIR/NAME.
publish_site_files() {  # NAME
  local folder=$dir/$1
  cp "$ca/$(identity_ca).pem" "$folder/identity_ca.pem"
  cp "$ca/$(permissions_ca).pem" "$folder/permissions_ca.pem"
  cp "$ca/$(identity_ca).crl.pem" "$folder/identity_crl.pem"
  cp "$dir/governance.p7s" "$folder/governance.p7s"
  chmod 0644 "$folder"/identity_ca.pem "$folder"/permissions_ca.pem "$folder"/identity_crl.pem \
    "$folder"/governance.p7s
}

sign_document() {  # IN OUT: S/MIME, text mode, signed by the permissions CA (as the plugin wants)
  openssl smime -sign -text -in "$1" -out "$2" -signer "$ca/$(permissions_ca).pem" \
    -inkey "$ca/$(permissions_ca).key"
  chmod 0644 "$2"
}

write_governance() {
  # Submessage (metadata) protection covers the serialized data inside the submessage, so one
  # AES-GCM pass per submessage makes a sample confidential and authentic between two
  # participants. Payload (data) protection adds a second pass that only matters when a sample
  # passes through a relay or a persistence service, which this system has none of.
  # Sign-only leaves the payload in clear: Fast DDS 2.9.1 fails to decode payloads under
  # data_protection_kind SIGN ("Error decoding encoded payload", driver_controls never arrives).
  local metadata=ENCRYPT data=NONE
  [[ $protection == sign ]] && metadata=SIGN
  [[ $protection == encrypt-payload ]] && data=ENCRYPT
  cat > "$dir/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- teleop governance of site $site, domain $domain (made by teleop-pki.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id>$domain</id></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$metadata</metadata_protection_kind>
          <data_protection_kind>$data</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
  sign_document "$dir/governance.xml" "$dir/governance.p7s"
}

topics_xml() {  # TOPIC...
  local topic
  echo "          <topics>"
  for topic in "$@"; do echo "            <topic>teleop/$topic</topic>"; done
  echo "          </topics>"
}
partitions_xml() {  # PARTITION...
  local partition
  echo "          <partitions>"
  for partition in "$@"; do echo "            <partition>$partition</partition>"; done
  echo "          </partitions>"
}
rule_xml() {  # publish|subscribe "TOPICS" PARTITION...
  local verb=$1 topics=$2
  shift 2
  echo "        <$verb>"
  # A list of words, some of them patterns ("*"): split, never expanded as file names.
  set -f
  # shellcheck disable=SC2086
  topics_xml $topics
  set +f
  partitions_xml "$@"
  echo "        </$verb>"
}

# The permissions document of identity NAME (role, vehicles in DIR/NAME/role and vehicles).
write_permissions() {  # NAME
  local name=$1 folder=$dir/$1 subject not_before not_after role_of partitions=()
  role_of=$(cat "$folder/role")
  local v
  for v in $(cat "$folder/vehicles"); do partitions+=("vehicle_$v"); done
  subject=$(openssl x509 -in "$folder/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  not_before=$(date -u -d "$(openssl x509 -in "$folder/cert.pem" -noout -startdate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "$(openssl x509 -in "$folder/cert.pem" -noout -enddate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- teleop permissions of $name (role $role_of) at site $site (made by teleop-pki.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id>$domain</id></domains>
XML
    case $role_of in
      master)
        rule_xml publish "driver_controls emergency_stop platform_state health" "${partitions[@]}"
        rule_xml subscribe "vehicle_state ranges health" "${partitions[@]}" ;;
      slave)
        rule_xml publish "vehicle_state ranges health" "${partitions[@]}"
        rule_xml subscribe "driver_controls emergency_stop health" "${partitions[@]}" ;;
      estop)
        rule_xml publish "emergency_stop health" "${partitions[@]}"
        rule_xml subscribe "health" "${partitions[@]}" ;;
      spy)
        # Every partition, and the default one (which "*" matches too).
        rule_xml subscribe "*" "*" ;;
      discovery-server) ;;
    esac
    cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } > "$folder/permissions.xml"
  chmod 0644 "$folder/permissions.xml"
  sign_document "$folder/permissions.xml" "$folder/permissions.p7s"
}

# A new key and certificate for identity NAME, signed by the identity CA.
issue_certificate() {  # NAME
  local folder=$dir/$1
  openssl ecparam -name prime256v1 -genkey -noout -out "$folder/key.pem.new"
  openssl req -new -sha256 -key "$folder/key.pem.new" -subj "/O=$site/CN=$1" -out "$folder/cert.csr"
  openssl ca -batch -config "$ca/$(identity_ca).cnf" -extensions identity -days "$days" \
    -notext -in "$folder/cert.csr" -out "$folder/cert.pem.new" 2> "$folder/ca.log" ||
    { cat "$folder/ca.log" >&2; die "openssl ca refused the certificate of $1"; }
  rm -f "$folder/cert.csr" "$folder/ca.log"
  mv "$folder/key.pem.new" "$folder/key.pem"
  mv "$folder/cert.pem.new" "$folder/cert.pem"
  chmod 0600 "$folder/key.pem"
  chmod 0644 "$folder/cert.pem"
}

valid_name() {
  [[ $1 =~ ^[A-Za-z0-9][A-Za-z0-9._-]*$ && $1 != ca && $1 != revoked ]] ||
    die "an identity name takes letters, digits, . _ - (and is not ca or revoked): \"$1\""
}

add_identity() {  # NAME ROLE VEHICLE...
  local name=$1 role_of=$2
  shift 2
  valid_name "$name"
  case $role_of in
    master | slave | estop | spy | discovery-server) ;;
    *) die "unknown role \"$role_of\" (master, slave, estop, spy, discovery-server)" ;;
  esac
  local folder=$dir/$name
  if [[ -f $folder/cert.pem ]]; then
    echo "kept $folder (role $(cat "$folder/role"), vehicles $(cat "$folder/vehicles"))"
    return
  fi
  [[ $role_of == spy || $role_of == discovery-server || $# -gt 0 ]] ||
    die "role $role_of needs --vehicle N (the vehicles it may command or report)"
  mkdir -p "$folder"
  chmod 0755 "$folder"
  echo "$role_of" > "$folder/role"
  echo "$*" > "$folder/vehicles"
  chmod 0644 "$folder/role" "$folder/vehicles"
  issue_certificate "$name"
  write_permissions "$name"
  publish_site_files "$name"
  echo "made $folder: $role_of, subject $(openssl x509 -in "$folder/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')${*:+, vehicles $*}, until $(openssl x509 -in "$folder/cert.pem" -noout -enddate | cut -d= -f2)"
}

# Every identity folder of the site.
identities() {
  local folder
  for folder in "$dir"/*/; do
    folder=${folder%/}
    [[ -f $folder/cert.pem && -f $folder/role ]] && basename "$folder"
  done
}

revoke_certificate() {  # CERT
  openssl ca -config "$ca/$(identity_ca).cnf" -revoke "$1" 2> /dev/null ||
    die "openssl ca could not revoke $1"
  make_crl "$(identity_ca)"
  local other
  for other in $(identities); do
    cp "$ca/$(identity_ca).crl.pem" "$dir/$other/identity_crl.pem"
  done
}

case $command in
  init)
    if [[ -f $conf ]]; then
      requested_site=$site requested_domain=$domain requested_ca=$ca_mode requested_protection=$protection
      load_site
      for pair in "site:$requested_site" "domain:$requested_domain" "ca_mode:$requested_ca" \
        "protection:$requested_protection"; do
        key=${pair%%:*} value=${pair#*:}
        [[ -z $value || $value == "${!key}" ]] ||
          die "$dir was made with $key=${!key}; a second init cannot change it to $value"
      done
      echo "kept $conf: site $site, domain $domain, $ca_mode CA(s), $protection"
    else
      site=${site:-teleop} domain=${domain:-42} ca_mode=${ca_mode:-one} protection=${protection:-encrypt}
      mkdir -p "$ca"
      chmod 0700 "$ca"
      printf 'site=%s\ndomain=%s\nca_mode=%s\nprotection=%s\n' "$site" "$domain" "$ca_mode" \
        "$protection" > "$conf"
      chmod 0644 "$conf"
      echo "made $conf: site $site, domain $domain, $ca_mode CA(s), $protection"
    fi
    make_ca identity_ca "teleop identity CA"
    [[ $ca_mode == two ]] && make_ca permissions_ca "teleop permissions CA"
    [[ -f $ca/$(identity_ca).crl.pem ]] || make_crl "$(identity_ca)"
    if [[ ! -f $dir/governance.p7s ]]; then
      write_governance
      echo "made $dir/governance.p7s (domain $domain, $protection)"
    fi
    [[ ${#vehicles[@]} -gt 0 ]] || vehicles=(1)
    add_identity master master "${vehicles[@]}"
    add_identity slave slave "${vehicles[@]}"
    add_identity estop estop "${vehicles[@]}"
    add_identity spy spy
    add_identity discovery-server discovery-server
    ;;
  add)
    load_site
    [[ -n $name ]] || die "add needs a NAME"
    [[ -n $role ]] || die "add needs --role"
    add_identity "$name" "$role" "${vehicles[@]}"
    ;;
  renew)
    load_site
    [[ -n $name ]] || die "renew needs a NAME"
    valid_name "$name"
    [[ -f $dir/$name/cert.pem ]] || die "no identity $name in $dir"
    cp "$dir/$name/cert.pem" "$dir/$name/cert.old.pem"
    issue_certificate "$name"
    write_permissions "$name"
    revoke_certificate "$dir/$name/cert.old.pem"
    rm -f "$dir/$name/cert.old.pem"
    publish_site_files "$name"
    echo "renewed $dir/$name: new key and certificate until $(openssl x509 -in "$dir/$name/cert.pem" -noout -enddate | cut -d= -f2); the old certificate is revoked"
    ;;
  revoke)
    load_site
    [[ -n $name ]] || die "revoke needs a NAME"
    valid_name "$name"
    [[ -f $dir/$name/cert.pem ]] || die "no identity $name in $dir"
    mkdir -p "$dir/revoked"
    target=$dir/revoked/$name.$(date -u +%Y%m%dT%H%M%SZ)
    mv "$dir/$name" "$target"
    revoke_certificate "$target/cert.pem"
    echo "revoked $name (its folder is now $target); copy identity_crl.pem of any identity to every host"
    ;;
  list)
    load_site
    echo "site $site, domain $domain, $ca_mode CA(s), $protection ($dir)"
    for id in $(identities); do
      printf '  %-18s %-16s vehicles %-8s %s, until %s\n' "$id" "$(cat "$dir/$id/role")" \
        "$(cat "$dir/$id/vehicles")" \
        "$(openssl x509 -in "$dir/$id/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')" \
        "$(openssl x509 -in "$dir/$id/cert.pem" -noout -enddate | cut -d= -f2)"
    done
    ;;
  *) usage 2 ;;
esac
