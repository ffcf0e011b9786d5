<CONVSIGNAL time="0.5" duration="0.8" type="brow_rasie"/>
