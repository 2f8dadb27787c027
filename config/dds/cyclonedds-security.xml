<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security for Surefoot (docs/dds-security.md): Cyclone's authentication, access-control
     and crypto plugins (Debian's libddsc0debian). Add it after a network configuration:
       CYCLONEDDS_URI="file://.../cyclonedds-loopback.xml,file://.../cyclonedds-security.xml"
     and name the PKI and the identity in the environment (Cyclone expands them):
       SUREFOOT_DDS_PKI       the folder scripts/dds-security-pki.sh made
       SUREFOOT_DDS_IDENTITY  operator, monitor, daemon or perception (a folder of the PKI) -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication"
                 finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${SUREFOOT_DDS_PKI}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${SUREFOOT_DDS_PKI}/${SUREFOOT_DDS_IDENTITY}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${SUREFOOT_DDS_PKI}/${SUREFOOT_DDS_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control"
                 finalizeFunction="finalize_access_control"/>
        <Governance>file:${SUREFOOT_DDS_PKI}/governance.p7s</Governance>
        <PermissionsCA>file:${SUREFOOT_DDS_PKI}/permissions_ca.pem</PermissionsCA>
        <Permissions>file:${SUREFOOT_DDS_PKI}/${SUREFOOT_DDS_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto"
                 finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
