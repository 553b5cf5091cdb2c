- nt
,ronment
